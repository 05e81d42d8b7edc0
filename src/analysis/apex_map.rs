//! The apex return map P: Σ → Σ of the running model (§V) on z = (ẋ, apex height), its
//! iteration with the paper's stopping rule, and its fixed point by Newton shooting.

use super::AnalysisError;
use crate::integrate::Tolerance;
use crate::math::{Matrix, Vec2, Vector};
use crate::model::running::RunningParams;
use crate::sim::{ApexState, RunningSim, SimError, StanceMonitors};

/// Gait metrics of one stride from apex to apex (Table III's quantities).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StrideMetrics {
    /// Apex-to-apex period T (s).
    pub period: f64,
    /// Contact time t_c (s).
    pub contact_time: f64,
    /// Flight time t_f = T − t_c (s).
    pub flight_time: f64,
    /// Duty factor t_c / (2T), eq. (17).
    pub duty_factor: f64,
    /// Largest leg-force magnitude (N).
    pub peak_force: f64,
    /// Leg angle to the horizontal at touchdown (deg).
    pub touchdown_angle_deg: f64,
    /// Vertical speed at touchdown (m/s).
    pub touchdown_vy: f64,
    /// Largest compression Δℓ (m).
    pub max_compression: f64,
    /// Time of maximum compression after touchdown (s).
    pub time_to_max_compression: f64,
}

/// The apex return map at fixed parameters and tolerance.
#[derive(Clone, Copy, Debug)]
pub struct ApexMap {
    /// Model parameters.
    pub params: RunningParams,
    /// Stance integration tolerance.
    pub tol: Tolerance,
}

impl ApexMap {
    /// The map with the default tolerance.
    pub fn new(params: RunningParams) -> Self {
        Self {
            params,
            tol: Tolerance::DEFAULT,
        }
    }

    /// One stride from the apex z = (ẋ, h): the next apex and the stride's metrics.
    pub fn stride(&self, speed: f64, height: f64) -> Result<(ApexState, StrideMetrics), SimError> {
        let mut sim = RunningSim::at_apex(self.params, 0.0, speed, height, self.tol)?;
        let apex = sim.next_apex(&mut ())?;
        Ok((apex, metrics(&sim, apex.t)))
    }

    /// The next apex P(z) from z = (ẋ, h) alone: [`stride`](Self::stride) without the stance
    /// monitors (the same apex, at less cost).
    pub fn next_apex(&self, speed: f64, height: f64) -> Result<ApexState, SimError> {
        RunningSim::at_apex(self.params, 0.0, speed, height, self.tol)?
            .with_monitors(StanceMonitors::None)
            .next_apex(&mut ())
    }

    /// P(z) − z for z = (ẋ, h).
    pub fn residual(&self, z: &Vector<2>) -> Result<Vector<2>, SimError> {
        let a = self.next_apex(z[0], z[1])?;
        Ok(Vector::<2>::new(a.speed() - z[0], a.height() - z[1]))
    }

    /// The Jacobian DP of the map by central differences (steps `h`·max(|z_i|, 1)).
    pub fn jacobian_fd(&self, z: &Vector<2>, h: f64) -> Result<Matrix<2>, SimError> {
        let mut j = Matrix::<2>::zeros();
        for k in 0..2 {
            let dk = h * z[k].abs().max(1.0);
            let mut zp = *z;
            let mut zm = *z;
            zp[k] += dk;
            zm[k] -= dk;
            let ap = self.next_apex(zp[0], zp[1])?;
            let am = self.next_apex(zm[0], zm[1])?;
            j[(0, k)] = (ap.speed() - am.speed()) / (2.0 * dk);
            j[(1, k)] = (ap.height() - am.height()) / (2.0 * dk);
        }
        Ok(j)
    }
}

fn metrics(sim: &RunningSim, t_apex: f64) -> StrideMetrics {
    let st = sim.stance();
    let period = t_apex;
    let tc = st.contact_time();
    StrideMetrics {
        period,
        contact_time: tc,
        flight_time: period - tc,
        duty_factor: tc / (2.0 * period),
        peak_force: st.peak_force,
        touchdown_angle_deg: st.touchdown_angle.to_degrees(),
        touchdown_vy: st.touchdown_state[3],
        max_compression: st.max_compression,
        time_to_max_compression: st.t_max_compression - st.t_touchdown,
    }
}

/// Result of iterating the map with the paper's stopping rule (Table I).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Convergence {
    /// k: the first apex return with ‖X_k − X_{k−1}‖ < tol (or the strides run when tol = 0).
    pub strides: usize,
    /// X_k = (x, ẋ, y, ẏ) relative to the last touchdown.
    pub state: Vector<4>,
    /// Absolute apex height of X_k (m).
    pub apex_height: f64,
    /// T_k = t_k − t_{k−1} (s).
    pub period: f64,
    /// The last ‖X_k − X_{k−1}‖.
    pub error: f64,
}

/// Iterates from the touchdown state X_0 = (0, ẋ0, 0, ẏ0) (Table I's protocol): k is the first
/// apex return with ‖X_k − X_{k−1}‖ < `tol`. With `tol = 0` it runs exactly `max_strides` strides.
pub fn iterate_from_touchdown(
    params: RunningParams,
    velocity: Vec2,
    tol: f64,
    max_strides: usize,
    integration: Tolerance,
) -> Result<Convergence, AnalysisError> {
    let mut sim = RunningSim::at_touchdown(params, 0.0, velocity, integration)?
        .with_monitors(StanceMonitors::None);
    let mut prev = Vector::<4>::new(0.0, velocity.x, 0.0, velocity.y);
    let mut t_prev = 0.0;
    let mut error = f64::INFINITY;
    for k in 1..=max_strides {
        let apex = sim.next_apex(&mut ())?;
        let xk = apex.relative();
        error = (xk - prev).norm();
        let out = Convergence {
            strides: k,
            state: xk,
            apex_height: apex.height(),
            period: apex.t - t_prev,
            error,
        };
        if error < tol || (tol == 0.0 && k == max_strides) {
            return Ok(out);
        }
        prev = xk;
        t_prev = apex.t;
    }
    Err(AnalysisError::NotConverged {
        strides: max_strides,
        error,
    })
}

/// A periodic orbit: the fixed point of the apex map and its gait metrics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitCycle {
    /// X* = (x*, ẋ*, y*, 0), relative to the touchdown (§V).
    pub fixed_point: Vector<4>,
    /// Absolute apex height (m).
    pub apex_height: f64,
    /// Gait metrics of the periodic stride.
    pub metrics: StrideMetrics,
    /// ‖P(z*) − z*‖ at the end of Newton's iteration.
    pub residual: f64,
    /// Newton iterations used.
    pub newton_iterations: usize,
}

/// Residual tolerance of Newton shooting, ‖F‖ < 1e-10 (issue acceptance).
pub const NEWTON_TOL: f64 = 1e-10;
const NEWTON_MAX_ITERATIONS: usize = 30;
/// Tolerance used inside shooting: tighter than the default so that ‖F‖ < 1e-10 is meaningful.
pub const SHOOTING_TOLERANCE: Tolerance = Tolerance {
    rtol: 1e-13,
    atol: 1e-14,
};

/// The fixed point of the apex map by Newton shooting on z = (ẋ, h), from `guess` or from a
/// start found by iterating the map (it converges: the orbits are stable).
///
/// # Example
///
/// The marathon limit cycle (Table III and Fig. 8 of the quartic paper: ẋ* = 5.461 m/s,
/// T* = 346 ms, t_c = 176 ms, f_max = 1725.5 N):
///
/// ```
/// use quartic_gait::analysis::fixed_point;
/// use quartic_gait::model::running::RunningParams;
///
/// let lc = fixed_point(RunningParams::marathon(), None)?;
/// assert!(lc.residual < 1e-10);
/// assert_eq!(lc.fixed_point[3], 0.0); // the apex: ẏ = 0
/// assert!((lc.fixed_point[1] - 5.4632).abs() < 1e-4);
/// assert!((lc.metrics.period - 0.34642).abs() < 1e-5);
/// assert!((lc.metrics.contact_time - 0.17605).abs() < 1e-5);
/// assert!((lc.metrics.peak_force - 1726.8).abs() < 0.1);
/// # Ok::<(), quartic_gait::analysis::AnalysisError>(())
/// ```
pub fn fixed_point(
    params: RunningParams,
    guess: Option<(f64, f64)>,
) -> Result<LimitCycle, AnalysisError> {
    let map = ApexMap {
        params,
        tol: SHOOTING_TOLERANCE,
    };
    let z0 = match guess {
        Some((v, h)) => Vector::<2>::new(v, h),
        None => starting_guess(&params)?,
    };
    newton(&map, z0)
}

/// Newton's method on F(z) = P(z) − z with a finite-difference Jacobian and step halving.
pub fn newton(map: &ApexMap, z0: Vector<2>) -> Result<LimitCycle, AnalysisError> {
    let mut z = z0;
    let mut f = map.residual(&z)?;
    for it in 0..NEWTON_MAX_ITERATIONS {
        if f.norm() < NEWTON_TOL {
            return finish(map, z, f.norm(), it);
        }
        let j = map.jacobian_fd(&z, 1e-6)? - Matrix::<2>::identity();
        let step = j
            .lu()
            .solve(&(-f))
            .filter(|s| s.iter().all(|v| v.is_finite()))
            .ok_or(AnalysisError::SingularJacobian {
                speed: z[0],
                height: z[1],
            })?;
        // Damped update: halve until the residual decreases and the stride is valid.
        let mut lambda = 1.0;
        loop {
            let zn = z + step * lambda;
            match map.residual(&zn) {
                Ok(fn_) if fn_.norm() < f.norm() || lambda < 1e-3 => {
                    z = zn;
                    f = fn_;
                    break;
                }
                Err(e) if lambda < 1e-3 => return Err(e.into()),
                _ => lambda *= 0.5,
            }
        }
    }
    if f.norm() < NEWTON_TOL {
        return finish(map, z, f.norm(), NEWTON_MAX_ITERATIONS);
    }
    Err(AnalysisError::NewtonDidNotConverge {
        iterations: NEWTON_MAX_ITERATIONS,
        residual: f.norm(),
    })
}

fn finish(
    map: &ApexMap,
    z: Vector<2>,
    residual: f64,
    it: usize,
) -> Result<LimitCycle, AnalysisError> {
    let (apex, metrics) = map.stride(z[0], z[1])?;
    Ok(LimitCycle {
        fixed_point: apex.relative(),
        apex_height: apex.height(),
        metrics,
        residual,
        newton_iterations: it,
    })
}

/// A start near the limit cycle: iterate the map from a few touchdown states until returns
/// agree to 1e-3. The touchdown speed is the linearized hop's impact speed ω·√(A² − α²) (§III).
fn starting_guess(params: &RunningParams) -> Result<Vector<2>, AnalysisError> {
    let (w, alpha) = (params.omega(), params.alpha());
    let a = crate::model::closed_form::linearized_amplitude(alpha, params.amplitude);
    let vy = -w * (a * a - alpha * alpha).max(1e-6).sqrt();
    let mut last_err = None;
    for vx in [2.5, 5.0, 1.0, 8.0] {
        match iterate_from_touchdown(*params, Vec2::new(vx, vy), 1e-3, 2000, Tolerance::DEFAULT) {
            Ok(c) => return Ok(Vector::<2>::new(c.state[1], c.apex_height)),
            Err(AnalysisError::Sim(e)) => last_err = Some(e),
            Err(AnalysisError::NotConverged { .. }) => {}
            Err(e) => return Err(e),
        }
    }
    Err(AnalysisError::NoPeriodicOrbit(
        last_err.unwrap_or(SimError::TooManyEvents { t: 0.0 }),
    ))
}
