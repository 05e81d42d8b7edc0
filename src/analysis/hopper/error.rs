//! Failures of the hopper analysis ([`HopperError`]), naming the phase [`Transition`] they
//! happen at, and the translation of the variational machinery's errors into them.

use crate::analysis::saltation::SaltationError;
use crate::integrate::IntegrateError;
use crate::model::ModelError;
use nalgebra::Vector2;

/// Which phase transition an error refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Transition {
    /// Flight to ground: the foot's impact (Σ_F2G, eq. 7).
    Touchdown,
    /// Ground to flight: the contact force vanishes (Σ_G2F, eq. 8).
    Liftoff,
}

impl std::fmt::Display for Transition {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Transition::Touchdown => "touchdown (F2G, z₂ = 0)",
            Transition::Liftoff => "liftoff (G2F, λ = 0)",
        })
    }
}

/// Failures of the hopper analysis, naming what went wrong.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum HopperError {
    /// A parameter is out of range (named).
    #[error(transparent)]
    InvalidParameter(#[from] ModelError),
    /// Newton shooting did not converge: no periodic orbit near the start.
    #[error(
        "no periodic orbit: Newton shooting did not converge after {iterations} iterations (‖F‖ = {residual:e})"
    )]
    NoPeriodicOrbit {
        /// Iterations run.
        iterations: usize,
        /// Last ‖u_e − u₀‖.
        residual: f64,
    },
    /// The Newton Jacobian J = M − I is singular (a multiplier of M is 1).
    #[error(
        "singular Newton step at z₁ = {z1} m, ż₁ = {z1_dot} m/s (J = M − I is singular: a multiplier of M is 1)"
    )]
    SingularNewtonStep {
        /// z₁ of the iterate (m).
        z1: f64,
        /// ż₁ of the iterate (m/s).
        z1_dot: f64,
    },
    /// The flow is tangent to a switching surface: the saltation matrix does not exist.
    #[error(
        "grazing {transition}: the flow is tangent to the switching surface (h_x·f = {rate:e})"
    )]
    Grazing {
        /// Where.
        transition: Transition,
        /// h_x·f⁻.
        rate: f64,
    },
    /// A phase never reached its switching surface.
    #[error(
        "the {transition} does not happen (within the step budget) after starting from z₁ = {z1} m, ż₁ = {z1_dot} m/s"
    )]
    NoTransition {
        /// The missing transition.
        transition: Transition,
        /// z₁ at the period start (m).
        z1: f64,
        /// ż₁ at the period start (m/s).
        z1_dot: f64,
    },
    /// The foot does not leave the ground at the period start (its free acceleration is ≤ 0).
    #[error(
        "no hop from z₁ = {z1} m, ż₁ = {z1_dot} m/s: the foot would accelerate into the ground ({foot_acceleration} m/s²)"
    )]
    NotHopping {
        /// z₁ (m).
        z1: f64,
        /// ż₁ (m/s).
        z1_dot: f64,
        /// z̈₂ under f_F at the start (m/s²).
        foot_acceleration: f64,
    },
    /// The eigenvalue iteration did not converge (non-finite matrix).
    #[error("the eigenvalues of the monodromy matrix could not be computed")]
    Eigenvalues,
    /// Integration failed.
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
    /// Any other failure of the variational machinery.
    #[error(transparent)]
    Saltation(SaltationError),
}

impl HopperError {
    pub(super) fn from_saltation(
        e: SaltationError,
        transition: Transition,
        u0: &Vector2<f64>,
    ) -> Self {
        match e {
            SaltationError::Grazing { rate } => HopperError::Grazing { transition, rate },
            SaltationError::NoCrossing => HopperError::NoTransition {
                transition,
                z1: u0[0],
                z1_dot: u0[1],
            },
            SaltationError::Integrate(i) => HopperError::Integrate(i),
            other => HopperError::Saltation(other),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saltation_failures_name_the_transition() {
        let u = Vector2::new(1.0, 1.0);
        assert_eq!(
            HopperError::from_saltation(
                SaltationError::Grazing { rate: 0.0 },
                Transition::Touchdown,
                &u
            ),
            HopperError::Grazing {
                transition: Transition::Touchdown,
                rate: 0.0
            }
        );
        let e = HopperError::from_saltation(SaltationError::NoCrossing, Transition::Liftoff, &u);
        assert!(matches!(
            e,
            HopperError::NoTransition {
                transition: Transition::Liftoff,
                ..
            }
        ));
        assert!(e.to_string().contains("liftoff"));
    }
}
