//! The steering map of the 3-D template: the heading change per stride Δψ(φ, v) of the steady
//! turning gait at steering offset φ and speed v, its yaw rate Δψ/T, and the largest turn at each
//! speed: where the turning gait exists, is stable, and keeps its leg force in the friction
//! cone.
//!
//! A steady turning gait is a fixed point of the apex map with the heading rotated out: by the
//! rotation and translation symmetry of the model a stride from the apex depends on the apex
//! speed v and height h alone (and on δ, φ), so the turning gait at speed v is the solution
//! (h, δ) of P_v(h, δ; φ) = (v, h), found by Newton's method with a finite-difference Jacobian.
//! The amplitude δ is the speed regulation of §V-B: the δ whose turning gait runs at v (at φ = 0
//! it is [`amplitude_for_speed`]'s δ), so that a turn at commanded speed v is run at v.
//!
//! The friction cone |F_h| ≤ μ_f·F_z on the ground reaction force. The leg is massless and the
//! force acts along it, so while the leg pushes (F > 0) the required friction
//! |F_h|/F_z = ‖û_h‖/û_z is the tangent of the leg's inclination from the vertical, whatever the
//! force's size: the cone is a bound on the leg's inclination, θ ≤ atan μ_f. The force is zero at
//! the touchdown and liftoff instants themselves but positive on the open stance between, where
//! the ratio is continuous; so its supremum over {F > 0} is its maximum over the closed stance,
//! endpoints included. No threshold on the force is used: a foot that bears any load at a leg
//! inclination beyond the cone slips, and the first instants of stance are where a turning
//! foot, placed at its touchdown inclination, bears its first load.

use super::SteeringError;
use super::floquet::spatial_apex_stability;
use crate::analysis::floquet::eigenvalues_2x2;
use crate::analysis::regulation::amplitude_for_speed;
use crate::integrate::{DenseIntegrator, DormandPrince853, Tolerance};
use crate::math::{Matrix, Vec3, Vector};
use crate::model::running::RunningParams;
use crate::model::running::spatial::{LegPlacement, SpatialStance, position};
use crate::sim::{SimError, SpatialSim, SpatialStanceRecord};

/// Coulomb friction coefficient of the friction-cone limit (issue 17).
pub const FRICTION_COEFFICIENT: f64 = 0.8;

/// Residual tolerance of the turning-gait Newton iteration (m/s, m).
const NEWTON_TOL: f64 = 1e-10;
const NEWTON_MAX_ITERATIONS: usize = 30;
/// Integration tolerance of the turning gaits (that of planar shooting).
const TOL: Tolerance = crate::analysis::SHOOTING_TOLERANCE;
/// Samples of the stance per integrator step at which the leg inclination is evaluated (on the
/// dense output; the inclination is smooth, and a step of DOP853 at this tolerance spans a few
/// ms of a ≈ 180 ms stance).
const SAMPLES_PER_STEP: usize = 16;

/// A steady turning gait of the 3-D template.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct TurningGait {
    /// Steering offset φ (rad; positive turns the leg's azimuth to the left).
    pub steering: f64,
    /// Apex horizontal speed v (m/s).
    pub speed: f64,
    /// Apex height h (m).
    pub apex_height: f64,
    /// Amplitude δ that runs this turn at v (m).
    pub amplitude: f64,
    /// Heading change per stride Δψ (rad).
    pub heading_change: f64,
    /// Apex-to-apex period T (s).
    pub period: f64,
    /// Contact time t_c (s).
    pub contact_time: f64,
    /// Yaw rate Δψ/T (rad/s).
    pub yaw_rate: f64,
    /// Turning radius v/|ψ̇| (m; infinite when straight).
    pub radius: f64,
    /// Mean lateral (centripetal) acceleration v·ψ̇ (m/s²).
    pub lateral_acceleration: f64,
    /// Largest leg-force magnitude (N).
    pub peak_force: f64,
    /// Largest required friction |F_h|/F_z over the stance (the tangent of the leg's largest
    /// inclination from the vertical).
    pub friction_required: f64,
    /// The sagittal Floquet multipliers of the turning gait's map on (speed, apex height),
    /// largest modulus first (real parts; both are real on the maps computed here, else the
    /// pair's real part).
    pub multipliers: [f64; 2],
    /// The largest modulus of the two.
    pub multiplier_modulus: f64,
    /// ‖P(h, δ) − (v, h)‖ at the end of Newton's iteration.
    pub residual: f64,
}

impl TurningGait {
    /// Whether the gait is stable: both sagittal multipliers inside the unit circle.
    pub fn is_stable(&self) -> bool {
        self.multiplier_modulus < 1.0
    }
}

/// One stride from the apex (v, h) heading along x with amplitude δ and steering φ: the next
/// apex's (speed, height), the heading change, the period and the stance record.
fn stride(
    params: &RunningParams,
    speed: f64,
    height: f64,
    delta: f64,
    steering: f64,
) -> Result<(Vector<2>, f64, f64, SpatialStanceRecord), SimError> {
    let p = params.with_amplitude(delta)?;
    let mut sim = SpatialSim::at_apex(
        p,
        LegPlacement::Vbla { steering },
        0.0,
        Vec3::new(0.0, 0.0, height),
        Vec3::new(speed, 0.0, 0.0),
        TOL,
    )?;
    let apex = sim.next_apex(&mut ())?;
    Ok((
        Vector::<2>::new(apex.speed(), apex.height()),
        apex.heading(),
        apex.t,
        *sim.stance(),
    ))
}

/// The largest required friction ‖û_h‖/û_z over a stance, from its touchdown state and foot,
/// integrated again on the dense output (see the module doc for the endpoints).
pub fn friction_required(
    params: &RunningParams,
    stance: &SpatialStanceRecord,
) -> Result<f64, SimError> {
    let field = SpatialStance::new(params, stance.foot);
    let ratio = |x: &Vector<6>| {
        let u = (position(x) - stance.foot).normalize();
        u.x.hypot(u.y) / u.z
    };
    let mut ig = DormandPrince853::<6>::new(TOL);
    ig.init(&field, stance.t_touchdown, stance.touchdown_state);
    let mut worst = ratio(&stance.touchdown_state).max(ratio(&stance.liftoff_state));
    for _ in 0..100_000 {
        if ig.t() >= stance.t_liftoff {
            return Ok(worst);
        }
        ig.step(&field, stance.t_liftoff)?;
        ig.prepare_dense(&field);
        let (t0, t1) = ig.last_step();
        for k in 1..=SAMPLES_PER_STEP {
            let t = t0 + (t1 - t0) * k as f64 / SAMPLES_PER_STEP as f64;
            worst = worst.max(ratio(&ig.interpolate(t)));
        }
    }
    Err(SimError::TooManyEvents {
        t: stance.t_liftoff,
    })
}

/// Largest step of the continuation in φ between solved turning gaits (rad): Newton's basin on
/// (h, δ) shrinks towards the limit, and from the straight gait a turn of 0.4 rad is outside it.
const CONTINUATION_STEP: f64 = 0.02;

/// The steady turning gait at speed `speed` and steering offset `steering`: continued in steps of
/// at most 0.02 rad from `from` (a turning gait at the same speed) or from the straight gait at
/// that speed ([`amplitude_for_speed`]), each step by Newton's method on (h, δ).
pub fn turning_gait(
    params: &RunningParams,
    speed: f64,
    steering: f64,
    from: Option<&TurningGait>,
) -> Result<TurningGait, SteeringError> {
    if !(speed.is_finite() && speed > 0.0) {
        return Err(SteeringError::InvalidSpeed(speed));
    }
    if !steering.is_finite() {
        return Err(SteeringError::InvalidSteering(steering));
    }
    let (phi0, mut guess) = match from {
        Some(g) if g.speed == speed => (g.steering, (g.apex_height, g.amplitude)),
        _ => {
            let g = amplitude_for_speed(params, speed)?;
            (0.0, (g.cycle.apex_height, g.params.amplitude))
        }
    };
    let steps = ((steering - phi0).abs() / CONTINUATION_STEP)
        .ceil()
        .max(1.0) as usize;
    for k in 1..steps {
        let phi = phi0 + (steering - phi0) * k as f64 / steps as f64;
        let g = solve_turning(params, speed, phi, guess)?;
        guess = (g.apex_height, g.amplitude);
    }
    solve_turning(params, speed, steering, guess)
}

/// Newton's method on (h, δ) for the turning gait at (speed, steering) from `guess`.
fn solve_turning(
    params: &RunningParams,
    speed: f64,
    steering: f64,
    guess: (f64, f64),
) -> Result<TurningGait, SteeringError> {
    let (h0, d0) = guess;
    let residual = |z: &Vector<2>| -> Result<Vector<2>, SimError> {
        let (next, ..) = stride(params, speed, z[0], z[1], steering)?;
        Ok(next - Vector::<2>::new(speed, z[0]))
    };
    let no_gait = |_| SteeringError::NoTurningGait { speed, steering };
    let mut z = Vector::<2>::new(h0, d0);
    let mut f = residual(&z).map_err(no_gait)?;
    let mut converged = f.norm() < NEWTON_TOL;
    for _ in 0..NEWTON_MAX_ITERATIONS {
        if converged {
            break;
        }
        let mut j = Matrix::<2>::zeros();
        for k in 0..2 {
            let dk = 1e-6 * z[k].abs().max(1e-3);
            let (mut zp, mut zm) = (z, z);
            zp[k] += dk;
            zm[k] -= dk;
            let col =
                (residual(&zp).map_err(no_gait)? - residual(&zm).map_err(no_gait)?) / (2.0 * dk);
            j.set_column(k, &col);
        }
        let step = j
            .lu()
            .solve(&(-f))
            .filter(|s| s.iter().all(|v| v.is_finite()))
            .ok_or(SteeringError::NoTurningGait { speed, steering })?;
        let mut lambda = 1.0;
        loop {
            let zn = z + step * lambda;
            match residual(&zn) {
                Ok(fn_) if fn_.norm() < f.norm() => {
                    (z, f) = (zn, fn_);
                    break;
                }
                _ if lambda < 1e-3 => return Err(SteeringError::NoTurningGait { speed, steering }),
                _ => lambda *= 0.5,
            }
        }
        converged = f.norm() < NEWTON_TOL;
    }
    if !converged {
        return Err(SteeringError::NoTurningGait { speed, steering });
    }
    let (_, dpsi, period, stance) = stride(params, speed, z[0], z[1], steering).map_err(no_gait)?;
    let p = params.with_amplitude(z[1]).map_err(SimError::from)?;
    let yaw_rate = dpsi / period;
    // The sagittal map on (v, h): the speed v' = ‖(ẋ', ẏ')‖ of the apex after a stride from
    // heading 0 (rows ẋ' = 3, ẏ' = 4, z' = 2 and columns z = 2, ẋ = 3 of the full Jacobian).
    let st = spatial_apex_stability(
        &p,
        &LegPlacement::Vbla { steering },
        &Vec3::new(0.0, 0.0, z[0]),
        &Vec3::new(speed, 0.0, 0.0),
        TOL,
    )?;
    let (c, s) = (dpsi.cos(), dpsi.sin());
    let dv = |col: usize| c * st.full[(3, col)] + s * st.full[(4, col)];
    let sagittal = Matrix::<2>::new(dv(3), dv(2), st.full[(2, 3)], st.full[(2, 2)]);
    let ev = eigenvalues_2x2(&sagittal);
    Ok(TurningGait {
        steering,
        speed,
        apex_height: z[0],
        amplitude: z[1],
        heading_change: dpsi,
        period,
        contact_time: stance.contact_time(),
        yaw_rate,
        radius: speed / yaw_rate.abs(),
        lateral_acceleration: speed * yaw_rate,
        peak_force: stance.peak_force,
        friction_required: friction_required(&p, &stance)?,
        multipliers: [ev[0].re, ev[1].re],
        multiplier_modulus: ev[0].modulus(),
        residual: f.norm(),
    })
}

/// Why the steering is limited where it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitReason {
    /// The friction cone: the required friction reaches μ_f.
    FrictionCone,
    /// The turning gait loses stability: a sagittal Floquet multiplier leaves the unit circle
    /// (at the marathon gait through −1, a period doubling).
    Unstable,
    /// No steady turning gait exists beyond (Newton fails to find one).
    NoTurningGait,
}

/// The largest steady turn at one speed.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SteeringLimit {
    /// The turning gait at the limit (its `steering` is the largest offset φ_max, its `yaw_rate`
    /// the largest yaw rate).
    pub gait: TurningGait,
    /// What limits it.
    pub reason: LimitReason,
    /// The friction coefficient μ_f of the cone.
    pub friction: f64,
}

/// The steering map at one speed: turning gaits from φ = 0 to the limit, and the limit.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SteeringCurve {
    /// Speed v (m/s).
    pub speed: f64,
    /// Turning gaits at offsets φ ascending from 0 to the limit's (Δψ(−φ) = −Δψ(φ) by the mirror
    /// symmetry y → −y).
    pub gaits: Vec<TurningGait>,
    /// The largest turn.
    pub limit: SteeringLimit,
}

/// Steps of the continuation in φ while bracketing the limit (rad).
const LIMIT_SCAN_STEP: f64 = 0.02;
/// The limit's offset is located to this (rad).
const LIMIT_TOL: f64 = 1e-6;
/// Largest offset scanned (rad): a leg turned a quarter turn out of the velocity plane.
const MAX_STEERING: f64 = std::f64::consts::FRAC_PI_2;

/// The largest steering offset φ ≥ 0 at speed `speed` whose turning gait exists, is stable (its
/// sagittal multipliers inside the unit circle) and keeps the required friction within
/// `friction` (μ_f): a scan in steps of 0.02 rad, continued from gait to gait, then bisection to
/// 1e-6 rad.
pub fn steering_limit(
    params: &RunningParams,
    speed: f64,
    friction: f64,
) -> Result<SteeringLimit, SteeringError> {
    if !(friction.is_finite() && friction > 0.0) {
        return Err(SteeringError::InvalidFriction(friction));
    }
    let straight = turning_gait(params, speed, 0.0, None)?;
    if straight.friction_required > friction {
        return Err(SteeringError::FrictionStraight {
            speed,
            required: straight.friction_required,
            friction,
        });
    }
    let mut inside = straight;
    let mut phi = 0.0;
    let (outside, reason) = loop {
        phi += LIMIT_SCAN_STEP;
        if phi > MAX_STEERING {
            return Ok(SteeringLimit {
                gait: inside,
                reason: LimitReason::NoTurningGait,
                friction,
            });
        }
        match turning_gait(params, speed, phi, Some(&inside)) {
            Ok(g) if g.friction_required <= friction && g.is_stable() => inside = g,
            Ok(g) if !g.is_stable() => break (phi, LimitReason::Unstable),
            Ok(_) => break (phi, LimitReason::FrictionCone),
            Err(SteeringError::NoTurningGait { .. }) => break (phi, LimitReason::NoTurningGait),
            Err(e) => return Err(e),
        }
    };
    let (mut lo, mut hi) = (inside.steering, outside);
    while hi - lo > LIMIT_TOL {
        let mid = 0.5 * (lo + hi);
        match turning_gait(params, speed, mid, Some(&inside)) {
            Ok(g) if g.friction_required <= friction && g.is_stable() => {
                inside = g;
                lo = mid;
            }
            Ok(_) | Err(SteeringError::NoTurningGait { .. }) => hi = mid,
            Err(e) => return Err(e),
        }
    }
    Ok(SteeringLimit {
        gait: inside,
        reason,
        friction,
    })
}

/// The steering map at `speed`: the limit under the friction cone μ_f = `friction`, and the
/// turning gaits at `points` (≥ 2) offsets evenly spaced from 0 to the limit's φ_max (the last is
/// the limit's gait), each continued from the one before.
pub fn steering_curve(
    params: &RunningParams,
    speed: f64,
    points: usize,
    friction: f64,
) -> Result<SteeringCurve, SteeringError> {
    if points < 2 {
        return Err(SteeringError::TooFewPoints(points));
    }
    let limit = steering_limit(params, speed, friction)?;
    let mut gaits: Vec<TurningGait> = Vec::with_capacity(points);
    for k in 0..points {
        let g = if k + 1 == points {
            limit.gait
        } else {
            let phi = limit.gait.steering * k as f64 / (points - 1) as f64;
            turning_gait(params, speed, phi, gaits.last())?
        };
        gaits.push(g);
    }
    Ok(SteeringCurve {
        speed,
        gaits,
        limit,
    })
}
