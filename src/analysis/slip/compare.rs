//! The approximate stance against the numerical one from the same touchdown.

use super::approx::ApproxStance;
use super::numerical::NumericalSlipMap;
use super::step::SlipError;
use crate::integrate::Tolerance;
use crate::model::ModelError;
use crate::model::slip::{Polar, SlipParams};

/// Contact time, largest compression and swept angle of one stance.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StanceSummary {
    /// Contact time t_c (s).
    pub contact_time: f64,
    /// Largest leg compression Δℓ_max (m).
    pub max_compression: f64,
    /// Swept angle Δφ (rad).
    pub swept_angle: f64,
}

/// The approximate stance (eqs. 18, 21–23) against the numerical one from the same touchdown.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StanceComparison {
    /// The numerical stance.
    pub numerical: StanceSummary,
    /// The approximate stance.
    pub approximate: StanceSummary,
    /// max |r_approx(t) − r_num(t)| over the common contact (m).
    pub max_radial_error: f64,
    /// max |φ_approx(t) − φ_num(t)| over the common contact (rad).
    pub max_angle_error: f64,
}

/// Compares the approximate stance with the numerical one from the apex `apex_height` at the
/// system energy `energy`, on `samples` points of the numerical contact.
pub fn compare_stance(
    params: SlipParams,
    energy: f64,
    apex_height: f64,
    tol: Tolerance,
    samples: usize,
) -> Result<StanceComparison, SlipError> {
    let map = NumericalSlipMap::new(params, energy, tol)?;
    let speed = params
        .apex_speed(energy, apex_height)
        .ok_or(ModelError::InvalidState(
            "apex height above E_s/(m·g): no forward speed",
        ))?;
    let td = params
        .touchdown(apex_height, speed)
        .ok_or(ModelError::InvalidState(
            "apex height below ℓ0·sin α0: no touchdown",
        ))?;
    let approx = ApproxStance::new(&params, &td.polar);
    let first = map.stance(&td, f64::INFINITY, &mut |_, _| {})?;
    let dt = first.contact_time / samples.max(1) as f64;
    let t_common = first.contact_time.min(approx.contact_time());
    let (mut dr, mut dphi): (f64, f64) = (0.0, 0.0);
    map.stance(&td, dt, &mut |t, x| {
        if t <= t_common {
            let q = Polar::from_cartesian(x);
            dr = dr.max((approx.radius(t) - q.r).abs());
            dphi = dphi.max((approx.angle(t) - q.phi).abs());
        }
    })?;
    Ok(StanceComparison {
        numerical: StanceSummary {
            contact_time: first.contact_time,
            max_compression: first.max_compression,
            swept_angle: first.swept_angle,
        },
        approximate: StanceSummary {
            contact_time: approx.contact_time(),
            max_compression: approx.max_compression(),
            swept_angle: approx.swept_angle(),
        },
        max_radial_error: dr,
        max_angle_error: dphi,
    })
}
