//! The quartic oscillator, eq. (2), and the accelerated quartic oscillator, eq. (3), in the
//! dimensionless time τ. State (x, x̊).

use super::{CrossingDirection, Guard, ModelError, VectorField, check};
use crate::math::Vector;

/// The quartic energy function h(x) = ε(x⁴/δ² − x²) (Fig. 1).
#[inline]
pub fn quartic_energy(epsilon: f64, delta: f64, x: f64) -> f64 {
    let x2 = x * x;
    epsilon * (x2 * x2 / (delta * delta) - x2)
}

/// The accelerated quartic oscillator, eq. (3): ẍ + ε(x⁴/δ² − x²)ẋ + x − α = 0.
/// With α = 0 it is the quartic oscillator, eq. (2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuarticOscillator {
    /// Energy regulation ε > 0.
    pub epsilon: f64,
    /// Amplitude parameter δ > α.
    pub delta: f64,
    /// Acceleration bias α ≥ 0 (0 for eq. 2).
    pub alpha: f64,
}

impl QuarticOscillator {
    /// The quartic oscillator, eq. (2) (α = 0).
    pub fn new(epsilon: f64, delta: f64) -> Result<Self, ModelError> {
        Self::accelerated(epsilon, delta, 0.0)
    }

    /// The accelerated quartic oscillator, eq. (3), with ε > 0, δ > α ≥ 0.
    pub fn accelerated(epsilon: f64, delta: f64, alpha: f64) -> Result<Self, ModelError> {
        check("energy_regulation", epsilon, epsilon > 0.0, "ε > 0")?;
        check("alpha", alpha, alpha >= 0.0, "α ≥ 0")?;
        check("amplitude", delta, delta > alpha, "δ > α")?;
        Ok(Self {
            epsilon,
            delta,
            alpha,
        })
    }
}

impl VectorField<2> for QuarticOscillator {
    fn rhs(&self, _t: f64, x: &Vector<2>) -> Vector<2> {
        let h = quartic_energy(self.epsilon, self.delta, x[0]);
        Vector::<2>::new(x[1], -h * x[1] - x[0] + self.alpha)
    }
}

/// Poincaré section at the maxima of x: x̊ = 0 crossed from positive to non-positive.
#[derive(Clone, Copy, Debug, Default)]
pub struct MaximumGuard;

impl Guard<2> for MaximumGuard {
    fn value(&self, _t: f64, x: &Vector<2>) -> f64 {
        x[1]
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::PositiveToNonPositive
    }
}

/// Section at the minima of x: x̊ = 0 crossed from negative to non-negative.
#[derive(Clone, Copy, Debug, Default)]
pub struct MinimumGuard;

impl Guard<2> for MinimumGuard {
    fn value(&self, _t: f64, x: &Vector<2>) -> f64 {
        x[1]
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::NegativeToNonNegative
    }
}
