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
//!
//! # Example
//!
//! One period of the harmonic oscillator ẍ = −x with [`DormandPrince853`]:
//!
//! ```
//! use quartic_gait::integrate::{DenseIntegrator, DormandPrince853, Tolerance};
//! use quartic_gait::math::Vector;
//! use quartic_gait::model::VectorField;
//!
//! /// ẍ = −x as the system (x, ẋ)' = (ẋ, −x).
//! struct Harmonic;
//! impl VectorField<2> for Harmonic {
//!     fn rhs(&self, _t: f64, x: &Vector<2>) -> Vector<2> {
//!         Vector::<2>::new(x[1], -x[0])
//!     }
//! }
//!
//! let mut ig = DormandPrince853::<2>::new(Tolerance::DEFAULT);
//! ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
//! let period = std::f64::consts::TAU;
//! while ig.t() < period {
//!     ig.step(&Harmonic, period)?;
//! }
//! assert_eq!(ig.t(), period); // the last step is shortened to land on it
//! assert!((ig.x()[0] - 1.0).abs() < 1e-11 && ig.x()[1].abs() < 1e-11);
//! assert_eq!(ig.stats().accepted, 28); // DOPRI5 takes 295 at this tolerance
//!
//! // The dense output of the last step, built on demand.
//! ig.prepare_dense(&Harmonic);
//! let (t0, t1) = ig.last_step();
//! let t = 0.5 * (t0 + t1);
//! assert!((ig.interpolate(t)[0] - t.cos()).abs() < 1e-11);
//! # Ok::<(), quartic_gait::integrate::IntegrateError>(())
//! ```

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
