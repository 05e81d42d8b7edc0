//! The numerical apex return map of the spring-mass model (Geyer et al. 2005, §2.2) and the step
//! counting of its Fig. 5.
//!
//! At a fixed system energy E_s the apex state is the apex height y alone (§2.2): ẋ follows
//! from E_s (eq. 24). One step maps the apex y_i to the next apex y_{i+1}: the flight to
//! touchdown in closed form (eq. 24), the stance integrated by Dormand–Prince 8(5,3) with the
//! liftoff and ground guards located on its dense output, and the flight to the apex in closed
//! form (eq. 25). Fig. 5 counts the *successful steps* from y0 = ℓ0 with E_s = m/2·ẋ0² + m·g·ℓ0;
//! a run is *stable* with more than [`STABLE_STEPS`] of them.
//!
//! A step fails (a [`StepFailure`], not an error) when the body cannot land (apex below
//! ℓ0·sin α0, or above E_s/(m·g)), falls (the centre of mass reaches the ground), or takes off
//! with a negative horizontal or vertical velocity (Fig. 5, interruption (i)).

use crate::analysis::slip_approx::{ApproxSlipMap, ApproxStance};
use crate::integrate::{
    self, Advance, DenseIntegrator, DormandPrince853, IntegrateError, Tolerance,
};
use crate::math::Vector;
use crate::model::slip::{
    Polar, SlipGroundGuard, SlipLiftoffGuard, SlipMaxCompressionGuard, SlipParams, SlipStance,
    Touchdown,
};
use crate::model::{Guard, ModelError, check};

/// Fig. 5: a run with more than this many successful steps is stable.
pub const STABLE_STEPS: usize = 24;

/// Integrator steps allowed in one stance.
const MAX_STANCE_STEPS: usize = 100_000;
/// A stance followed for this many periods 2π/√(k/m) without liftoff or fall is an error.
const MAX_STANCE_PERIODS: f64 = 50.0;

/// Errors of the SLIP analysis (bad input or a failed computation), never a step failure.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SlipError {
    /// A parameter or initial value is out of range.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The stance integration failed.
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
    /// The stance neither lifted off nor fell.
    #[error("the stance did not end within {duration} s (no liftoff and no fall)")]
    NoLiftoff {
        /// How long the stance was followed [s].
        duration: f64,
    },
    /// The a = 0 relations need Ẽs ≥ Ẽs_min(α0), eq. (32).
    #[error(
        "no a = 0 fixed point: dimensionless energy Ẽs = {energy} is below Ẽs_min(α0) = {minimum} (eq. 32)"
    )]
    BelowMinimumEnergy {
        /// The given Ẽs.
        energy: f64,
        /// Ẽs_min(α0).
        minimum: f64,
    },
    /// An edge search was not given a stable start, or found no unstable value up to its end.
    #[error(
        "no stability edge bracketed: {inside} is {}, and up to {outside} {}",
        if *.inside_stable { "stable" } else { "not stable" },
        if *.outside_stable { "everything is stable" } else { "a value is not stable" }
    )]
    NotBracketed {
        /// The end meant to be stable.
        inside: f64,
        /// Whether it is.
        inside_stable: bool,
        /// Where the search stopped.
        outside: f64,
        /// Whether every value up to there was stable.
        outside_stable: bool,
    },
    /// The fixed-point search failed.
    #[error("no fixed point of the apex map found near y = {guess} m ({reason})")]
    NoFixedPoint {
        /// Start of the search [m].
        guess: f64,
        /// Why it stopped.
        reason: &'static str,
    },
}

/// Why a step did not reach the next apex.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum StepFailure {
    /// The apex is below the touchdown height ℓ0·sin α0: the leg would be in the ground.
    NoTouchdown {
        /// Apex height [m].
        apex_height: f64,
        /// ℓ0·sin α0 [m].
        touchdown_height: f64,
    },
    /// The apex is above E_s/(m·g): no forward speed is left (eq. 27 has no real root).
    NotEnoughEnergy {
        /// Apex height [m].
        apex_height: f64,
        /// E_s/(m·g) [m].
        max_height: f64,
    },
    /// The centre of mass reached the ground in stance.
    Fell,
    /// Negative horizontal take-off velocity (running backwards, Fig. 5 (i)).
    Backward {
        /// ẋ_TO [m/s].
        speed: f64,
    },
    /// Negative vertical take-off velocity (Fig. 5 (i)).
    Descending {
        /// ẏ_TO [m/s].
        vertical_speed: f64,
    },
}

impl std::fmt::Display for StepFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NoTouchdown {
                apex_height,
                touchdown_height,
            } => write!(
                f,
                "no touchdown: apex {apex_height:.4} m below the landing height {touchdown_height:.4} m"
            ),
            Self::NotEnoughEnergy {
                apex_height,
                max_height,
            } => write!(
                f,
                "apex {apex_height:.4} m above E_s/(m·g) = {max_height:.4} m"
            ),
            Self::Fell => write!(f, "fell: the centre of mass reached the ground"),
            Self::Backward { speed } => {
                write!(f, "backward take-off: ẋ_TO = {speed:.4} m/s")
            }
            Self::Descending { vertical_speed } => {
                write!(f, "descending take-off: ẏ_TO = {vertical_speed:.4} m/s")
            }
        }
    }
}

/// One application of an apex return map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepOutcome {
    /// The next apex height y_{i+1} [m].
    Apex(f64),
    /// The step failed.
    Failed(StepFailure),
}

/// An apex return map y_i ↦ y_{i+1} at a fixed system energy (§2.2).
pub trait ApexReturnMap {
    /// The model parameters.
    fn params(&self) -> &SlipParams;
    /// The system energy E_s [J].
    fn energy(&self) -> f64;
    /// One step from the apex height `y` [m].
    fn step(&self, y: f64) -> Result<StepOutcome, SlipError>;
}

/// The numerical apex return map: stance integrated by DOP853, flight in closed form.
#[derive(Clone, Copy, Debug)]
pub struct NumericalSlipMap {
    params: SlipParams,
    energy: f64,
    tol: Tolerance,
}

/// How a numerical stance ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StanceEnd {
    /// Liftoff at this stance-frame state (foot at the origin).
    Liftoff(Vector<4>),
    /// The centre of mass reached the ground at this state.
    Fell(Vector<4>),
}

/// A numerically integrated stance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NumericalStance {
    /// How it ended.
    pub end: StanceEnd,
    /// Contact time t_c [s] (time to the end).
    pub contact_time: f64,
    /// Largest leg compression Δℓ_max [m].
    pub max_compression: f64,
    /// Angle swept Δφ = φ_end − φ_TD [rad] (negative running forward).
    pub swept_angle: f64,
}

impl NumericalSlipMap {
    /// The map at the system energy `energy` [J] (finite, > 0).
    pub fn new(params: SlipParams, energy: f64, tol: Tolerance) -> Result<Self, SlipError> {
        check("energy", energy, energy > 0.0, "must be > 0 J")?;
        Ok(Self {
            params,
            energy,
            tol,
        })
    }

    /// The map at the energy of the apex (height y0, speed ẋ0): E_s = m/2·ẋ0² + m·g·y0 (Fig. 5).
    pub fn from_apex(
        params: SlipParams,
        apex_height: f64,
        speed: f64,
        tol: Tolerance,
    ) -> Result<Self, SlipError> {
        let energy = apex_energy(&params, apex_height, speed)?;
        Self::new(params, energy, tol)
    }

    /// Integrates the stance from the touchdown `td`; `on_sample(t, x)` sees the stance-frame
    /// state every `sample_dt` seconds from the touchdown (pass ∞ for none).
    pub fn stance(
        &self,
        td: &Touchdown,
        sample_dt: f64,
        on_sample: &mut dyn FnMut(f64, &Vector<4>),
    ) -> Result<NumericalStance, SlipError> {
        let p = &self.params;
        let st = SlipStance::new(p);
        let x0 = p.stance_start(td.velocity);
        let mut ig = DormandPrince853::<4>::new(self.tol);
        ig.init(&st, 0.0, x0);
        let liftoff = SlipLiftoffGuard(&st);
        let guards: [&dyn Guard<4>; 2] = [&liftoff, &SlipGroundGuard];
        let monitors: [&dyn Guard<4>; 1] = [&SlipMaxCompressionGuard];
        let t_cap = MAX_STANCE_PERIODS * std::f64::consts::TAU / (p.stiffness / p.mass).sqrt();
        let mut max_compression: f64 = 0.0;
        let mut next_sample = if sample_dt > 0.0 && sample_dt.is_finite() {
            0.0
        } else {
            f64::INFINITY
        };
        loop {
            while next_sample <= ig.t() {
                on_sample(ig.t(), ig.x());
                next_sample += sample_dt;
            }
            let target = next_sample.min(t_cap);
            let r = integrate::advance_monitored(
                &mut ig,
                &st,
                &guards,
                &monitors,
                &mut |c| max_compression = max_compression.max(st.compression(&c.x)),
                target,
                MAX_STANCE_STEPS,
            )?;
            match r {
                Advance::Reached => {
                    if ig.t() >= t_cap {
                        return Err(SlipError::NoLiftoff { duration: t_cap });
                    }
                }
                Advance::StepLimit => {
                    return Err(IntegrateError::MaxSteps {
                        steps: MAX_STANCE_STEPS,
                        t: ig.t(),
                    }
                    .into());
                }
                Advance::Event(c) => {
                    let end = if c.guard == 0 {
                        StanceEnd::Liftoff(c.x)
                    } else {
                        StanceEnd::Fell(c.x)
                    };
                    let phi = Polar::from_cartesian(&c.x).phi;
                    return Ok(NumericalStance {
                        end,
                        contact_time: c.t,
                        max_compression,
                        swept_angle: phi - td.polar.phi,
                    });
                }
            }
        }
    }
}

impl ApexReturnMap for NumericalSlipMap {
    fn params(&self) -> &SlipParams {
        &self.params
    }
    fn energy(&self) -> f64 {
        self.energy
    }
    fn step(&self, y: f64) -> Result<StepOutcome, SlipError> {
        let p = &self.params;
        check("apex_height", y, true, "must be finite")?;
        let Some(speed) = p.apex_speed(self.energy, y) else {
            return Ok(StepOutcome::Failed(StepFailure::NotEnoughEnergy {
                apex_height: y,
                max_height: self.energy / (p.mass * p.gravity),
            }));
        };
        let Some(td) = p.touchdown(y, speed) else {
            return Ok(StepOutcome::Failed(StepFailure::NoTouchdown {
                apex_height: y,
                touchdown_height: p.touchdown_height(),
            }));
        };
        let s = self.stance(&td, f64::INFINITY, &mut |_, _| {})?;
        Ok(match s.end {
            StanceEnd::Fell(_) => StepOutcome::Failed(StepFailure::Fell),
            StanceEnd::Liftoff(x) => liftoff_outcome(p, x[1], x[3], x[2]),
        })
    }
}

/// The outcome of a take-off with velocity (ẋ_TO, ẏ_TO) at height y_TO, eq. (25).
#[inline]
pub(crate) fn liftoff_outcome(p: &SlipParams, vx: f64, vy: f64, y: f64) -> StepOutcome {
    if vx < 0.0 {
        StepOutcome::Failed(StepFailure::Backward { speed: vx })
    } else if vy < 0.0 {
        StepOutcome::Failed(StepFailure::Descending { vertical_speed: vy })
    } else {
        StepOutcome::Apex(y + vy * vy / (2.0 * p.gravity))
    }
}

/// E_s = m/2·ẋ0² + m·g·y0 for a validated apex (y0 > 0, ẋ0 > 0, both finite).
pub fn apex_energy(params: &SlipParams, apex_height: f64, speed: f64) -> Result<f64, SlipError> {
    check(
        "apex_height",
        apex_height,
        apex_height > 0.0,
        "must be > 0 m",
    )?;
    check("speed", speed, speed > 0.0, "must be > 0 m/s")?;
    Ok(params.system_energy(apex_height, speed))
}

/// The successful steps of one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepCount {
    /// Successful steps (apex to apex).
    pub steps: usize,
    /// Why the run stopped, or `None` when it reached `max_steps`.
    pub failure: Option<StepFailure>,
}

impl StepCount {
    /// Fig. 5: stable means more than [`STABLE_STEPS`] successful steps.
    pub fn stable(&self) -> bool {
        self.steps > STABLE_STEPS
    }
}

/// Counts the successful steps from the apex `y0` (at most `max_steps`), calling `on_apex` with
/// each new apex height (Fig. 5).
pub fn count_steps(
    map: &impl ApexReturnMap,
    y0: f64,
    max_steps: usize,
    on_apex: &mut dyn FnMut(f64),
) -> Result<StepCount, SlipError> {
    check("apex_height", y0, y0 > 0.0, "must be > 0 m")?;
    let mut y = y0;
    for steps in 0..max_steps {
        match map.step(y)? {
            StepOutcome::Apex(next) => {
                on_apex(next);
                y = next;
            }
            StepOutcome::Failed(f) => {
                return Ok(StepCount {
                    steps,
                    failure: Some(f),
                });
            }
        }
    }
    Ok(StepCount {
        steps: max_steps,
        failure: None,
    })
}

/// Whether the run of Fig. 5 from y0 = ℓ0 with speed ẋ0 is stable (more than 24 steps):
/// numerically (`approximate = false`) or with the approximate map of eq. (26).
pub fn is_stable(
    params: SlipParams,
    speed: f64,
    approximate: bool,
    tol: Tolerance,
) -> Result<bool, SlipError> {
    let y0 = params.leg_length;
    let n = STABLE_STEPS + 1;
    let c = if approximate {
        count_steps(
            &ApproxSlipMap::from_apex(params, y0, speed)?,
            y0,
            n,
            &mut |_| {},
        )?
    } else {
        count_steps(
            &NumericalSlipMap::from_apex(params, y0, speed, tol)?,
            y0,
            n,
            &mut |_| {},
        )?
    };
    Ok(c.stable())
}

/// The edge of the stability region around a stable value `inside` of one parameter, towards
/// `outside`: marches from `inside` in steps of `step` (like the parameter grid of Fig. 5) to
/// the first value that is not stable, then bisects between it and the last stable value to a
/// bracket narrower than `tol`; returns the bracket's midpoint. Marching first makes the edge
/// the one of the connected stable interval containing `inside`, not of an island beyond it.
pub fn stability_edge(
    mut stable: impl FnMut(f64) -> Result<bool, SlipError>,
    inside: f64,
    outside: f64,
    step: f64,
    tol: f64,
) -> Result<f64, SlipError> {
    let unbracketed = |inside_stable| SlipError::NotBracketed {
        inside,
        inside_stable,
        outside,
        outside_stable: true,
    };
    if !stable(inside)? {
        return Err(unbracketed(false));
    }
    let dir = (outside - inside).signum();
    let n = ((outside - inside).abs() / step.abs()).ceil();
    if !(1.0..=1e6).contains(&n) {
        return Err(unbracketed(true));
    }
    let (mut a, mut b) = (inside, None);
    for i in 1..=n as usize {
        let v = if i == n as usize {
            outside
        } else {
            inside + dir * step.abs() * i as f64
        };
        if stable(v)? {
            a = v;
        } else {
            b = Some(v);
            break;
        }
    }
    let Some(mut b) = b else {
        return Err(unbracketed(true));
    };
    for _ in 0..200 {
        if (b - a).abs() <= tol {
            break;
        }
        let m = 0.5 * (a + b);
        if stable(m)? {
            a = m;
        } else {
            b = m;
        }
    }
    Ok(0.5 * (a + b))
}

/// A fixed point y* = y_{i+1}(y*) of an apex map by the secant method from `guess` [m].
pub fn fixed_point(map: &impl ApexReturnMap, guess: f64) -> Result<f64, SlipError> {
    let f = |y: f64| -> Result<f64, SlipError> {
        match map.step(y)? {
            StepOutcome::Apex(next) => Ok(next - y),
            StepOutcome::Failed(_) => Err(SlipError::NoFixedPoint {
                guess,
                reason: "a step failed",
            }),
        }
    };
    let (mut y0, mut y1) = (guess, guess + 1e-4 * map.params().leg_length);
    let (mut f0, mut f1) = (f(y0)?, f(y1)?);
    for _ in 0..50 {
        if f1 == 0.0 || (y1 - y0).abs() < 1e-13 * map.params().leg_length {
            return Ok(y1);
        }
        if f1 == f0 {
            return Err(SlipError::NoFixedPoint {
                guess,
                reason: "flat secant",
            });
        }
        let y2 = y1 - f1 * (y1 - y0) / (f1 - f0);
        (y0, f0) = (y1, f1);
        y1 = y2;
        f1 = f(y1)?;
    }
    Err(SlipError::NoFixedPoint {
        guess,
        reason: "no convergence in 50 secant steps",
    })
}

/// Contact time, largest compression and swept angle of one stance.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StanceSummary {
    /// Contact time t_c [s].
    pub contact_time: f64,
    /// Largest leg compression Δℓ_max [m].
    pub max_compression: f64,
    /// Swept angle Δφ [rad].
    pub swept_angle: f64,
}

/// The approximate stance (eqs. 18, 21–23) against the numerical one from the same touchdown.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StanceComparison {
    /// The numerical stance.
    pub numerical: StanceSummary,
    /// The approximate stance.
    pub approximate: StanceSummary,
    /// max |r_approx(t) − r_num(t)| over the common contact [m].
    pub max_radial_error: f64,
    /// max |φ_approx(t) − φ_num(t)| over the common contact [rad].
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
