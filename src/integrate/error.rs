//! How an integration fails: the error type shared by the integrators and the event driver.

/// Integration failures, with where they happened.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum IntegrateError {
    /// The step size fell below what floating point can resolve.
    #[error(
        "step size {h:e} s too small at t = {t} s: the vector field is too stiff or singular here"
    )]
    StepSizeTooSmall {
        /// Time of the failure.
        t: f64,
        /// Last step size tried.
        h: f64,
    },
    /// The state became non-finite.
    #[error("non-finite state at t = {t} s")]
    NonFinite {
        /// Time of the failure.
        t: f64,
    },
    /// Too many steps without reaching the target.
    #[error("more than {steps} steps without reaching t_end, at t = {t} s")]
    MaxSteps {
        /// Steps taken.
        steps: usize,
        /// Time reached.
        t: f64,
    },
    /// A step was asked to end at or before the current time.
    #[error("cannot step from t = {t} s to t_end = {t_end} s")]
    NoProgress {
        /// Current time.
        t: f64,
        /// Requested end.
        t_end: f64,
    },
    /// A guard's root could not be bracketed or refined (non-finite guard value).
    #[error("guard {guard} could not be located in [{t_lo}, {t_hi}] s")]
    RootNotConverged {
        /// Index of the guard.
        guard: usize,
        /// Bracket start.
        t_lo: f64,
        /// Bracket end.
        t_hi: f64,
    },
}
