//! Integrators for hybrid systems: adaptive Dormand–Prince methods with dense output — 5(4)
//! ([`DormandPrince54`]) and 8(5,3) ([`DormandPrince853`]) — and guard location by root finding
//! on that dense output.
//!
//! - [`DenseIntegrator`]: the one-step interface both methods implement (`dense.rs`).
//! - [`advance`] / [`advance_monitored`]: step towards a target time and stop at the first guard
//!   crossing in the guard's direction, for any [`DenseIntegrator`] (`events.rs`).
//! - [`Tolerance`]: the error tolerances of the step-size control (`step_control.rs`).
//! - [`IntegrateError`]: how an integration fails (`error.rs`).
//! - `dopri5.rs`, `dop853.rs` (with its Butcher tableau in `dop853_tableau.rs`): the methods.

mod dense;
mod dop853;
mod dop853_tableau;
mod dopri5;
mod error;
mod events;
mod step_control;

pub use self::dense::{DenseIntegrator, Stats, hermite};
pub use self::dop853::DormandPrince853;
pub use self::dopri5::DormandPrince54;
pub use self::error::IntegrateError;
pub use self::events::{Advance, Crossing, SCAN_POINTS, advance, advance_monitored};
pub use self::step_control::Tolerance;

#[cfg(test)]
mod tests;
