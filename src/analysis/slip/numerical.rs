//! The numerical apex return map: the stance integrated by Dormand–Prince 8(5,3) with the
//! liftoff and ground guards located on its dense output, the flights in closed form.

use super::step::{
    ApexReturnMap, SlipError, StepFailure, StepOutcome, apex_energy, liftoff_outcome,
};
use crate::integrate::{
    self, Advance, DenseIntegrator, DormandPrince853, IntegrateError, Tolerance,
};
use crate::math::Vector;
use crate::model::slip::{
    Polar, SlipGroundGuard, SlipLiftoffGuard, SlipMaxCompressionGuard, SlipParams, SlipStance,
    Touchdown,
};
use crate::model::{Guard, check};

/// Integrator steps allowed in one stance.
const MAX_STANCE_STEPS: usize = 100_000;
/// A stance followed for this many periods 2π/√(k/m) without liftoff or fall is an error.
const MAX_STANCE_PERIODS: f64 = 50.0;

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
    /// Contact time t_c (s): the time to the end.
    pub contact_time: f64,
    /// Largest leg compression Δℓ_max (m).
    pub max_compression: f64,
    /// Angle swept Δφ = φ_end − φ_TD (rad; negative running forward).
    pub swept_angle: f64,
}

impl NumericalSlipMap {
    /// The map at the system energy `energy` (J; finite, > 0).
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
