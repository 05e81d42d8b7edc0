//! Models as pure code: vector fields, guards and resets, written out separately.
//!
//! Conventions (as in Drake's `simulator.h`): a hybrid system flows by ẋ = f(t, x) in a mode
//! until a guard g(t, x) crosses zero in its declared direction; the reset then maps the state
//! just before the event, x⁻, to the state just after, x⁺. Guards are defined on the half-open
//! interval (t₀, t₁] of a step, so a zero on a step boundary fires once.
//!
//! Nothing here integrates, allocates or does I/O; the integrators live in [`crate::integrate`].

use crate::math::Vector;

pub mod closed_form;
pub mod hop;
pub mod oscillator;
pub mod parameterization;
pub mod running;
pub mod slip;
pub mod two_mass_hopper;

/// A vector field ẋ = f(t, x) of dimension `N`.
pub trait VectorField<const N: usize> {
    /// Whether integrators may fuse their multiply–adds for this system: true for fields meant
    /// for code compiled with FMA (see `math::FUSED`). A constant for each type.
    #[inline(always)]
    fn fused_multiply_add(&self) -> bool {
        crate::math::FUSED
    }
    /// The time derivative of the state, f(t, x).
    fn rhs(&self, t: f64, x: &Vector<N>) -> Vector<N>;
}

/// A vector field with its Jacobian f_x (for the variational equation Φ̇ = f_x Φ).
pub trait Linearization<const N: usize>: VectorField<N> {
    /// ∂f/∂x at (t, x).
    fn dfdx(&self, t: f64, x: &Vector<N>) -> crate::math::Matrix<N>;
}

/// The direction in which a guard fires (Drake's `WitnessFunctionDirection`); a crossing
/// located by the integrator is [`integrate::Crossing`](crate::integrate::Crossing).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CrossingDirection {
    /// From g > 0 to g ≤ 0.
    PositiveToNonPositive,
    /// From g < 0 to g ≥ 0.
    NegativeToNonNegative,
    /// Either of the above.
    Either,
}

impl CrossingDirection {
    /// Whether the pair of values (at the start, at the end of an interval) is a crossing.
    pub fn fires(self, before: f64, after: f64) -> bool {
        match self {
            Self::PositiveToNonPositive => before > 0.0 && after <= 0.0,
            Self::NegativeToNonNegative => before < 0.0 && after >= 0.0,
            Self::Either => (before > 0.0 && after <= 0.0) || (before < 0.0 && after >= 0.0),
        }
    }
}

/// A guard (witness) function: its value and the direction in which it fires.
pub trait Guard<const N: usize> {
    /// The signed guard value g(t, x); its zero is the event surface.
    fn value(&self, t: f64, x: &Vector<N>) -> f64;
    /// The crossing direction that triggers the event.
    fn direction(&self) -> CrossingDirection;
}

/// A guard made of a function and a direction.
#[derive(Clone, Copy, Debug)]
pub struct FnGuard<F> {
    /// The guard value g(t, x).
    pub g: F,
    /// The triggering direction.
    pub direction: CrossingDirection,
}

impl<const N: usize, F: Fn(f64, &Vector<N>) -> f64> Guard<N> for FnGuard<F> {
    fn value(&self, t: f64, x: &Vector<N>) -> f64 {
        (self.g)(t, x)
    }
    fn direction(&self) -> CrossingDirection {
        self.direction
    }
}

/// Errors in model parameters or states: which parameter, its value and what is required.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A parameter is out of its physical range.
    #[error("parameter `{name}` = {value} is invalid: {requirement}")]
    InvalidParameter {
        /// Parameter name as in the parameter file.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy.
        requirement: &'static str,
    },
    /// A state is not usable as an initial condition.
    #[error("invalid state: {0}")]
    InvalidState(&'static str),
}

/// Checks that `value` is finite and satisfies `ok`, else names the parameter.
pub(crate) fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    requirement: &'static str,
) -> Result<f64, ModelError> {
    if value.is_finite() && ok {
        Ok(value)
    } else {
        Err(ModelError::InvalidParameter {
            name,
            value,
            requirement,
        })
    }
}
