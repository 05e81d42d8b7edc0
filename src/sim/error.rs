//! How the running simulator fails ([`SimError`]).

use super::driver::MAX_EVENTS_PER_ADVANCE;
use crate::integrate::IntegrateError;
use crate::model::ModelError;

/// Simulation failures.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SimError {
    /// Invalid parameters or initial state.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The stance integration failed.
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
    /// The VBLA foot point is at or below the floor when the descent begins: no touchdown
    /// crossing can happen.
    #[error(
        "the state never touches down: at t = {t} s, when the descent begins, the VBLA foot point is {foot_height} m from the floor (raise the apex or shorten the leg)"
    )]
    NeverTouchesDown {
        /// Time of the check (s).
        t: f64,
        /// Foot-point height (m).
        foot_height: f64,
    },
    /// The stance did not end: the hop has no flight (α ≥ A, §IV).
    #[error(
        "no liftoff within {duration} s of the touchdown at t = {t_touchdown} s: the gait has no flight (δ too small for α = g/ω², see eq. 9)"
    )]
    NoLiftoff {
        /// Touchdown time (s).
        t_touchdown: f64,
        /// How long the stance was followed (s).
        duration: f64,
    },
    /// The apex forward speed is not positive.
    #[error(
        "backward running: forward speed {speed} m/s at the apex at t = {t} s (the model runs forward only)"
    )]
    BackwardRunning {
        /// Apex time (s).
        t: f64,
        /// Forward speed (m/s).
        speed: f64,
    },
    /// The simulator fell earlier and must be reset.
    #[error("the model fell (centre of mass reached the floor at t = {t} s); reset it")]
    Fallen {
        /// Time of the fall (s).
        t: f64,
    },
    /// More events than expected in one advance (a chattering contact).
    #[error(
        "more than {MAX_EVENTS_PER_ADVANCE} events in one advance ending at t = {t} s (grazing contact)"
    )]
    TooManyEvents {
        /// Target time (s).
        t: f64,
    },
}
