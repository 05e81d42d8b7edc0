//! Speed regulation by the amplitude δ (§V-B): the δ whose limit cycle runs at a target speed,
//! the sensitivity d(ẋ*)/dδ from the variational equations, and a stride-to-stride controller.

use super::floquet::{ApexStability, apex_stability, fixed_point_amplitude_sensitivity};
use super::{AnalysisError, ApexMap, LimitCycle, SHOOTING_TOLERANCE, fixed_point};
use crate::math::{Vector, roots::brent};
use crate::model::running::RunningParams;

/// The limit cycle that runs at a target speed, and its sensitivity to δ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RegulatedGait {
    /// Parameters with the regulated amplitude δ.
    pub params: RunningParams,
    /// The limit cycle at that δ.
    pub cycle: LimitCycle,
    /// d(ẋ*)/dδ and d(h*)/dδ at the fixed point (m/s per m, m per m).
    pub sensitivity: nalgebra::Vector2<f64>,
    /// Stability of the apex map at the fixed point.
    pub stability: ApexStability,
}

/// Why a target speed cannot be regulated.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum RegulationError {
    /// The target lies outside the speeds reachable by δ (with the others fixed).
    #[error(
        "target speed {target} m/s is out of reach by the amplitude δ: the limit cycles found span {min_speed:.4}–{max_speed:.4} m/s (δ {min_delta:.4}–{max_delta:.4} m); change the stiffness or the leg length for this speed"
    )]
    OutOfReach {
        /// The target (m/s).
        target: f64,
        /// Slowest limit cycle found (m/s).
        min_speed: f64,
        /// Fastest limit cycle found (m/s).
        max_speed: f64,
        /// δ of the slowest (m).
        min_delta: f64,
        /// δ of the fastest (m).
        max_delta: f64,
    },
    /// The target is not a finite positive speed.
    #[error("target speed must be a finite positive number, got {0}")]
    InvalidTarget(f64),
    /// An analysis step failed.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
}

/// Fixed-point speed at amplitude δ, with a warm start.
fn speed_at(
    p: &RunningParams,
    delta: f64,
    guess: Option<(f64, f64)>,
) -> Result<LimitCycle, AnalysisError> {
    let q = p
        .with_amplitude(delta)
        .map_err(crate::sim::SimError::from)?;
    match guess.map(|g| fixed_point(q, Some(g))) {
        Some(Ok(lc)) => Ok(lc),
        _ => fixed_point(q, None),
    }
}

/// The δ whose limit cycle has forward speed `target`: a bracket grown geometrically from the
/// current δ (steps of 2 %) until the speed error changes sign, then Brent's method to 1e-10 m/s.
pub fn amplitude_for_speed(
    params: &RunningParams,
    target: f64,
) -> Result<RegulatedGait, RegulationError> {
    if !(target.is_finite() && target > 0.0) {
        return Err(RegulationError::InvalidTarget(target));
    }
    let p = params
        .validated()
        .map_err(|e| AnalysisError::Sim(e.into()))?;
    let d0 = p.amplitude;
    let lc0 = speed_at(&p, d0, None)?;
    let f0 = lc0.fixed_point[1] - target;
    // The speed grows with δ (Table III); walk towards the target.
    let up = f0 < 0.0;
    let (mut lo, mut f_lo, mut lc_lo) = (d0, f0, lc0);
    let (mut seen_min, mut seen_max) = ((lc0.fixed_point[1], d0), (lc0.fixed_point[1], d0));
    let alpha = p.alpha();
    let mut bracket = None;
    for _ in 0..60 {
        let d = if up {
            lo * 1.02
        } else {
            (lo / 1.02).max(alpha * (1.0 + 1e-6))
        };
        if d >= p.leg_length || d == lo {
            break;
        }
        let guess = Some((lc_lo.fixed_point[1], lc_lo.apex_height));
        let Ok(lc) = speed_at(&p, d, guess) else {
            break;
        };
        let v = lc.fixed_point[1];
        if v < seen_min.0 {
            seen_min = (v, d);
        }
        if v > seen_max.0 {
            seen_max = (v, d);
        }
        let f = v - target;
        if f.signum() != f_lo.signum() || f == 0.0 {
            bracket = Some((lo, f_lo, lc_lo, d, f, lc));
            break;
        }
        (lo, f_lo, lc_lo) = (d, f, lc);
    }
    let Some((a, fa, lca, b, fb, _)) = bracket else {
        if f0 == 0.0 {
            return finish(&p, d0);
        }
        return Err(RegulationError::OutOfReach {
            target,
            min_speed: seen_min.0,
            max_speed: seen_max.0,
            min_delta: seen_min.1,
            max_delta: seen_max.1,
        });
    };
    let mut failure = None;
    let guess = (lca.fixed_point[1], lca.apex_height);
    let root = brent(
        |d| match speed_at(&p, d, Some(guess)) {
            Ok(lc) => lc.fixed_point[1] - target,
            Err(e) => {
                failure = Some(e);
                f64::NAN
            }
        },
        a,
        b,
        fa,
        fb,
    );
    if let Some(e) = failure {
        return Err(e.into());
    }
    let root = root.ok_or(AnalysisError::NewtonDidNotConverge {
        iterations: 0,
        residual: f64::NAN,
    })?;
    finish(&p, root.t)
}

fn finish(p: &RunningParams, delta: f64) -> Result<RegulatedGait, RegulationError> {
    let params = p
        .with_amplitude(delta)
        .map_err(|e| AnalysisError::Sim(e.into()))?;
    let cycle = fixed_point(params, None)?;
    let stability = apex_stability(
        &params,
        cycle.fixed_point[1],
        cycle.apex_height,
        SHOOTING_TOLERANCE,
    )?;
    let sensitivity = fixed_point_amplitude_sensitivity(&stability)?;
    Ok(RegulatedGait {
        params,
        cycle,
        sensitivity,
        stability,
    })
}

/// A stride-to-stride speed controller: at each apex it sets δ for the coming stride.
///
/// Feed-forward: δ_ff = δ(v_c), the regulated amplitude of the commanded speed. Correction: with
/// the linearized apex map about that limit cycle, z_{k+1} − z* ≈ DP·(z_k − z*) + (∂P/∂δ)·Δδ, choose
/// Δδ so that the predicted next speed equals v_c (one-step deadbeat on speed; the height follows
/// its own, stable, multiplier). Δδ is limited to ±`max_correction`·δ_ff.
#[derive(Clone, Copy, Debug)]
pub struct SpeedController {
    gait: RegulatedGait,
    commanded: f64,
    /// Largest relative correction |Δδ|/δ_ff.
    pub max_correction: f64,
}

impl SpeedController {
    /// A controller for the commanded speed `v_c` on the model `params`.
    pub fn new(params: &RunningParams, commanded: f64) -> Result<Self, RegulationError> {
        let gait = amplitude_for_speed(params, commanded)?;
        Ok(Self {
            gait,
            commanded,
            max_correction: 0.6,
        })
    }

    /// A new command: recomputes the feed-forward (off the real-time path: tens of ms).
    pub fn command(&mut self, commanded: f64) -> Result<(), RegulationError> {
        self.gait = amplitude_for_speed(&self.gait.params, commanded)?;
        self.commanded = commanded;
        Ok(())
    }

    /// The commanded speed (m/s).
    pub fn commanded(&self) -> f64 {
        self.commanded
    }

    /// The feed-forward gait.
    pub fn gait(&self) -> &RegulatedGait {
        &self.gait
    }

    /// δ for the stride that starts at the apex (speed, height).
    pub fn amplitude(&self, speed: f64, height: f64) -> f64 {
        let g = &self.gait;
        let z_star = Vector::<2>::new(g.cycle.fixed_point[1], g.cycle.apex_height);
        let dz = Vector::<2>::new(speed, height) - z_star;
        let predicted = z_star[0] + (g.stability.jacobian.row(0) * dz)[0];
        let b = g.stability.amplitude_sensitivity[0];
        let d_ff = g.params.amplitude;
        let corr = if b.abs() > 1e-12 {
            (self.commanded - predicted) / b
        } else {
            0.0
        };
        let lim = self.max_correction * d_ff;
        (d_ff + corr.clamp(-lim, lim)).max(g.params.alpha() * 1.1)
    }

    /// Simulates `strides` strides from the apex (speed, height) under the controller, with the
    /// command changed to `commands[k]` before stride k (if given); returns the apex speeds.
    pub fn simulate(
        &mut self,
        speed: f64,
        height: f64,
        commands: &[f64],
        tol: crate::integrate::Tolerance,
    ) -> Result<Vec<(f64, f64, f64)>, RegulationError> {
        let mut z = (speed, height);
        let mut out = Vec::with_capacity(commands.len());
        for &c in commands {
            if c != self.commanded {
                self.command(c)?;
            }
            let delta = self.amplitude(z.0, z.1);
            let params = self
                .gait
                .params
                .with_amplitude(delta)
                .map_err(|e| AnalysisError::Sim(e.into()))?;
            let apex = ApexMap { params, tol }
                .next_apex(z.0, z.1)
                .map_err(AnalysisError::from)?;
            z = (apex.speed(), apex.height());
            out.push((z.0, z.1, delta));
        }
        Ok(out)
    }
}
