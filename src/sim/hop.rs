//! Simulator of the hop-in-place model, eq. (12): stance and flight phases switched at x = 0.

use crate::integrate::{
    self, Advance, DenseIntegrator, DormandPrince54, IntegrateError, Tolerance,
};
use crate::math::Vector;
use crate::model::Guard;
use crate::model::hop::{HopInPlace, HopLiftoff, HopPhase, HopTouchdown};

/// The hop-in-place model's hybrid state.
#[derive(Clone, Debug)]
pub struct HopSim {
    model: HopInPlace,
    phase: HopPhase,
    ig: DormandPrince54<2>,
    /// Number of liftoffs so far.
    pub liftoffs: u64,
}

impl HopSim {
    /// Starts at (t0, x0) = (compression, compression rate); the phase follows from the sign of x.
    pub fn new(model: HopInPlace, t0: f64, x0: Vector<2>, tol: Tolerance) -> Self {
        let phase = if x0[0] >= 0.0 {
            HopPhase::Stance
        } else {
            HopPhase::Flight
        };
        let mut ig = DormandPrince54::new(tol);
        ig.init(&model.phase(phase), t0, x0);
        Self {
            model,
            phase,
            ig,
            liftoffs: 0,
        }
    }

    /// Current time, state and phase.
    pub fn state(&self) -> (f64, Vector<2>, HopPhase) {
        (self.ig.t(), *self.ig.x(), self.phase)
    }

    /// Advances to `t_end`, switching phases at each crossing of x = 0; calls `on_step` after
    /// every accepted step and event with (t, x, phase).
    pub fn run_until(
        &mut self,
        t_end: f64,
        mut on_step: impl FnMut(f64, &Vector<2>, HopPhase),
    ) -> Result<(), IntegrateError> {
        while self.ig.t() < t_end {
            let field = self.model.phase(self.phase);
            let guard: &dyn Guard<2> = match self.phase {
                HopPhase::Stance => &HopLiftoff,
                HopPhase::Flight => &HopTouchdown,
            };
            // One step at a time so that callers see the trajectory.
            let t_step = self.ig.t();
            match integrate::advance(&mut self.ig, &field, &[guard], t_end, 1)? {
                Advance::Reached | Advance::StepLimit => {}
                Advance::Event(c) => {
                    self.phase = match self.phase {
                        HopPhase::Stance => {
                            self.liftoffs += 1;
                            HopPhase::Flight
                        }
                        HopPhase::Flight => HopPhase::Stance,
                    };
                    self.ig.init(&self.model.phase(self.phase), c.t, c.x);
                }
            }
            if self.ig.t() > t_step {
                on_step(self.ig.t(), self.ig.x(), self.phase);
            }
        }
        Ok(())
    }
}
