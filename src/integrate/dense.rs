//! The interface of an adaptive one-step integrator with dense output ([`DenseIntegrator`]),
//! which the event driver ([`advance`](super::advance)) is written against, its work counters
//! ([`Stats`]), and the cubic Hermite interpolant used for cheap sign scans.

use super::IntegrateError;
use crate::math::Vector;
use crate::model::VectorField;

/// An adaptive one-step integrator with dense output on its last step: what
/// [`advance`](super::advance) needs.
///
/// After a successful [`step`](Self::step) the solution is at [`t`](Self::t) and
/// [`interpolate`](Self::interpolate) covers `[t_prev, t]`, exactly at both ends; after
/// [`rewind_to`](Self::rewind_to) the dense output of that step stays valid. After a failed
/// step the state is unchanged.
pub trait DenseIntegrator<const N: usize> {
    /// Starts (or restarts after a reset) at (t0, x0).
    fn init<S: VectorField<N>>(&mut self, sys: &S, t0: f64, x0: Vector<N>);
    /// Takes one accepted step, ending no later than `t_end` (exactly at `t_end` if reached).
    fn step<S: VectorField<N>>(&mut self, sys: &S, t_end: f64) -> Result<(), IntegrateError>;
    /// Current time.
    fn t(&self) -> f64;
    /// Start of the last step.
    fn t_prev(&self) -> f64;
    /// Current state.
    fn x(&self) -> &Vector<N>;
    /// Makes the dense output of the last accepted step available (methods may build it lazily,
    /// at the cost of extra evaluations); needed before [`interpolate`](Self::interpolate) and
    /// [`rewind_to`](Self::rewind_to).
    fn prepare_dense<S: VectorField<N>>(&mut self, sys: &S);
    /// Dense output at `t` in the last accepted step (after [`prepare_dense`](Self::prepare_dense)).
    fn interpolate(&self, t: f64) -> Vector<N>;
    /// A cheap interpolant of the last step, exact at both ends (e.g. cubic Hermite), for sign
    /// scans that decide whether the dense output is needed at all.
    fn hermite(&self, t: f64) -> Vector<N>;
    /// Moves the current point back to `t` in the last step, returning the state there (after
    /// [`prepare_dense`](Self::prepare_dense)).
    fn rewind_to(&mut self, t: f64) -> Vector<N>;
    /// The interval covered by the last accepted step's dense output.
    fn last_step(&self) -> (f64, f64);
    /// Work counters.
    fn stats(&self) -> Stats;
}

/// Work counters.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected steps.
    pub rejected: u64,
    /// Vector-field evaluations.
    pub evaluations: u64,
}

/// The cubic Hermite interpolant at θ ∈ [0, 1] of a step of size `h` from (x0, f0) to (x1, f1).
#[inline]
pub fn hermite<const N: usize>(
    theta: f64,
    h: f64,
    (x0, f0): (&Vector<N>, &Vector<N>),
    (x1, f1): (&Vector<N>, &Vector<N>),
) -> Vector<N> {
    let (t2, t3) = (theta * theta, theta * theta * theta);
    let h01 = 3.0 * t2 - 2.0 * t3;
    let h10 = (theta - 2.0 * t2 + t3) * h;
    let h11 = (t3 - t2) * h;
    x0 + (x1 - x0) * h01 + f0 * h10 + f1 * h11
}
