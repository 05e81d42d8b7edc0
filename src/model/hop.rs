//! The hop-in-place model, eqs. (10)–(12): the accelerated quartic oscillator in physical time
//! during stance (x ≥ 0, x the leg compression), free fall during flight (x < 0).
//! State (x, ẋ); x grows downward, so gravity is +ω²α = +g.

use super::{CrossingDirection, Guard, ModelError, VectorField, check};
use crate::math::Vector;
use crate::model::oscillator::quartic_energy;

/// Parameters of eqs. (10)–(11).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HopInPlace {
    /// Stance frequency ω = √(k/m) (1/s).
    pub omega: f64,
    /// Energy regulation ε (1/m²).
    pub epsilon: f64,
    /// Amplitude parameter δ (m), δ > α.
    pub delta: f64,
    /// Acceleration bias α = g/ω² (m), eq. (11).
    pub alpha: f64,
}

/// Phase of the hop: stance (x ≥ 0) or flight (x < 0), eq. (12).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HopPhase {
    /// Leg on the ground, eq. (10).
    Stance,
    /// Ballistic, ẍ = ω²α.
    Flight,
}

impl HopInPlace {
    /// Validated parameters (ω > 0, ε ≥ 0, δ > α = g/ω²).
    pub fn new(omega: f64, epsilon: f64, delta: f64, gravity: f64) -> Result<Self, ModelError> {
        check("omega", omega, omega > 0.0, "ω > 0")?;
        check("energy_regulation", epsilon, epsilon >= 0.0, "ε ≥ 0")?;
        check("gravity", gravity, gravity > 0.0, "g > 0")?;
        let alpha = gravity / (omega * omega);
        check("amplitude", delta, delta > alpha, "δ > α = g/ω²")?;
        Ok(Self {
            omega,
            epsilon,
            delta,
            alpha,
        })
    }

    /// The vector field of one phase.
    pub fn phase(&self, phase: HopPhase) -> HopField<'_> {
        HopField { model: self, phase }
    }
}

/// The vector field of [`HopInPlace`] in a given phase.
#[derive(Clone, Copy, Debug)]
pub struct HopField<'a> {
    model: &'a HopInPlace,
    phase: HopPhase,
}

impl VectorField<2> for HopField<'_> {
    fn rhs(&self, _t: f64, x: &Vector<2>) -> Vector<2> {
        let m = self.model;
        let w2 = m.omega * m.omega;
        let acc = match self.phase {
            HopPhase::Stance => {
                -m.omega * quartic_energy(m.epsilon, m.delta, x[0]) * x[1] - w2 * (x[0] - m.alpha)
            }
            HopPhase::Flight => w2 * m.alpha,
        };
        Vector::<2>::new(x[1], acc)
    }
}

/// Liftoff: compression x falls through zero (stance → flight).
#[derive(Clone, Copy, Debug, Default)]
pub struct HopLiftoff;

impl Guard<2> for HopLiftoff {
    fn value(&self, _t: f64, x: &Vector<2>) -> f64 {
        x[0]
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::PositiveToNonPositive
    }
}

/// Touchdown: compression x rises through zero (flight → stance).
#[derive(Clone, Copy, Debug, Default)]
pub struct HopTouchdown;

impl Guard<2> for HopTouchdown {
    fn value(&self, _t: f64, x: &Vector<2>) -> f64 {
        x[0]
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::NegativeToNonNegative
    }
}
