//! The special case a = 0 of the approximate stance (Geyer et al. §4.3): symmetric contacts,
//! their fixed point and the stiffness they need, in closed form.

use super::step::SlipError;
use crate::model::{ModelError, check};
use std::f64::consts::{FRAC_PI_2, PI};

/// The a = 0 fixed point of §4.3 (dimensionless: heights in ℓ0, stiffness k̃ = k·ℓ0/(m·g)).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct A0FixedPoint {
    /// Angle of attack α0 (rad).
    pub angle_of_attack: f64,
    /// Dimensionless system energy Ẽs.
    pub energy: f64,
    /// Ẽs_min(α0), eq. (32).
    pub min_energy: f64,
    /// The required dimensionless stiffness k̃(α0, Ẽs), eq. (33).
    pub k_tilde: f64,
    /// k̃_min(α0) at Ẽs_min, eq. (34).
    pub min_k_tilde: f64,
    /// The fixed-point apex height y*/ℓ0, eq. (30).
    pub apex_height: f64,
    /// The swept angle Δφ = 2α0 − π of the symmetric contact (rad), eq. (28).
    pub swept_angle: f64,
}

fn check_angle(alpha0: f64) -> Result<f64, ModelError> {
    check(
        "angle_of_attack",
        alpha0,
        alpha0 > 0.0 && alpha0 < FRAC_PI_2,
        "must be in (0, π/2) rad, i.e. (0°, 90°)",
    )
}

/// Ẽs_min(α0) = 1/(2·sin²α0) + sin α0, eq. (32): the least energy with an a = 0 apex.
pub fn a0_min_energy(alpha0: f64) -> Result<f64, SlipError> {
    let s = check_angle(alpha0)?.sin();
    Ok(0.5 / (s * s) + s)
}

/// √(2Ẽs − 1 − 2·sin α0) (eqs. 28, 30, 33), after checking Ẽs ≥ Ẽs_min (eq. 32).
fn root_term(alpha0: f64, energy: f64) -> Result<f64, SlipError> {
    let minimum = a0_min_energy(alpha0)?;
    check("energy", energy, energy > 0.0, "must be > 0")?;
    if energy < minimum {
        return Err(SlipError::BelowMinimumEnergy { energy, minimum });
    }
    Ok((2.0 * energy - 1.0 - 2.0 * alpha0.sin()).sqrt())
}

/// The a = 0 apex height y/ℓ0 = sin α0 + ½·(cos α0 − sin α0·√(2Ẽs − 1 − 2 sin α0))², eq. (30).
pub fn a0_apex_height(alpha0: f64, energy: f64) -> Result<f64, SlipError> {
    let q = root_term(alpha0, energy)?;
    let (s, c) = alpha0.sin_cos();
    let d = c - s * q;
    Ok(s + 0.5 * d * d)
}

/// The a = 0 stiffness for symmetric contacts, eq. (33):
/// k̃ = [π + √(π² + 32·(π/2 − α0)·√(2Ẽs − 1 − 2 sin α0))]² / (16·(π/2 − α0)²) − 3.
pub fn a0_stiffness(alpha0: f64, energy: f64) -> Result<f64, SlipError> {
    let q = root_term(alpha0, energy)?;
    Ok(k_tilde_of(alpha0, q))
}

fn k_tilde_of(alpha0: f64, q: f64) -> f64 {
    let beta = FRAC_PI_2 - alpha0;
    let n = PI + (PI * PI + 32.0 * beta * q).sqrt();
    n * n / (16.0 * beta * beta) - 3.0
}

/// k̃_min(α0), eq. (34): eq. (33) at Ẽs_min, where √(2Ẽs − 1 − 2 sin α0) = cot α0.
pub fn a0_min_stiffness(alpha0: f64) -> Result<f64, SlipError> {
    let a = check_angle(alpha0)?;
    Ok(k_tilde_of(a, a.cos() / a.sin()))
}

/// The a = 0 swept angle, eq. (28):
/// Δφ = −2/√(k̃ + 3)·(π/2 + 2·√((2Ẽs − 1 − 2 sin α0)/(k̃ + 3))).
pub fn a0_swept_angle(k_tilde: f64, alpha0: f64, energy: f64) -> Result<f64, SlipError> {
    check("k_tilde", k_tilde, k_tilde > 0.0, "must be > 0")?;
    let q = root_term(alpha0, energy)?;
    let s = (k_tilde + 3.0).sqrt();
    Ok(-2.0 / s * (FRAC_PI_2 + 2.0 * q / s))
}

/// The a = 0 fixed point for α0 (rad) and Ẽs: eqs. (30), (32)–(34), (28).
pub fn a0_fixed_point(alpha0: f64, energy: f64) -> Result<A0FixedPoint, SlipError> {
    let k_tilde = a0_stiffness(alpha0, energy)?;
    Ok(A0FixedPoint {
        angle_of_attack: alpha0,
        energy,
        min_energy: a0_min_energy(alpha0)?,
        k_tilde,
        min_k_tilde: a0_min_stiffness(alpha0)?,
        apex_height: a0_apex_height(alpha0, energy)?,
        swept_angle: a0_swept_angle(k_tilde, alpha0, energy)?,
    })
}
