//! Integrators for hybrid systems: an adaptive Dormand–Prince 5(4) method with dense output,
//! and guard location by root finding on that dense output.
//!
//! [`advance`] takes integrator steps towards a target time and stops at the first guard
//! crossing in the guard's direction. Each step is scanned on [`SCAN_POINTS`] sub-intervals of
//! its dense output, so two crossings inside one step are not missed (unless closer together
//! than a sub-interval); the crossing is then located by Brent's method on the interpolant to
//! machine precision. The same driver serves the offline mode (target = ∞) and the real-time
//! mode (target = t + dt, landing exactly on it).

use crate::math::Vector;
use crate::model::{Guard, VectorField};

pub mod dopri5;

pub use dopri5::{DormandPrince54, Stats, Tolerance};

/// Sub-intervals of each step on which guard signs are sampled.
pub const SCAN_POINTS: usize = 4;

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

/// A located guard crossing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing<const N: usize> {
    /// Index of the guard in the slice given to [`advance`].
    pub guard: usize,
    /// Event time t* (the root of the guard on the dense output).
    pub t: f64,
    /// State x⁻ at t*, before any reset.
    pub x: Vector<N>,
}

/// How [`advance`] stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Advance<const N: usize> {
    /// The target time was reached without a crossing; the integrator is at the target.
    Reached,
    /// `max_steps` steps were taken without reaching the target or a crossing.
    StepLimit,
    /// A guard crossed; the integrator has been rewound to the crossing time and must be
    /// re-`init`ed (with the reset state) before stepping on.
    Event(Crossing<N>),
}

/// Integrates until `t_end` or the earliest crossing of one of `guards`, whichever is first.
///
/// Crossings are searched on (t_prev, t] of each step; the earliest over all guards wins.
/// Pass `t_end = f64::INFINITY` for the offline mode.
pub fn advance<const N: usize, S: VectorField<N>>(
    ig: &mut DormandPrince54<N>,
    sys: &S,
    guards: &[&dyn Guard<N>],
    t_end: f64,
    max_steps: usize,
) -> Result<Advance<N>, IntegrateError> {
    advance_monitored(ig, sys, guards, &[], &mut |_| {}, t_end, max_steps)
}

/// Most monitor crossings reported per step.
const MAX_MONITOR_CROSSINGS: usize = 16;

/// Like [`advance`], and also reports the crossings of `monitors` (guards that stop nothing,
/// e.g. maximum compression) through `on_monitor`, in time order, without interrupting the
/// integration: the trajectory is the same as without them. `Crossing::guard` indexes
/// `monitors` there.
pub fn advance_monitored<const N: usize, S: VectorField<N>>(
    ig: &mut DormandPrince54<N>,
    sys: &S,
    guards: &[&dyn Guard<N>],
    monitors: &[&dyn Guard<N>],
    on_monitor: &mut dyn FnMut(Crossing<N>),
    t_end: f64,
    max_steps: usize,
) -> Result<Advance<N>, IntegrateError> {
    for _ in 0..max_steps {
        if ig.t() >= t_end {
            return Ok(Advance::Reached);
        }
        let t0 = ig.t();
        let x0 = *ig.x();
        ig.step(sys, t_end)?;
        let stop = earliest_crossing(ig, guards, t0, &x0)?;
        if !monitors.is_empty() {
            report_monitors(
                ig,
                monitors,
                t0,
                &x0,
                stop.map_or(ig.t(), |c| c.t),
                on_monitor,
            )?;
        }
        if let Some(c) = stop {
            ig.rewind_to(c.t);
            return Ok(Advance::Event(c));
        }
    }
    Ok(if ig.t() >= t_end {
        Advance::Reached
    } else {
        Advance::StepLimit
    })
}

/// Finds every monitor crossing on (t0, t_stop] of the last step (one per sub-interval) and
/// reports them in time order.
fn report_monitors<const N: usize>(
    ig: &DormandPrince54<N>,
    monitors: &[&dyn Guard<N>],
    t0: f64,
    x0: &Vector<N>,
    t_stop: f64,
    on_monitor: &mut dyn FnMut(Crossing<N>),
) -> Result<(), IntegrateError> {
    let t1 = ig.t();
    let mut found = [None::<Crossing<N>>; MAX_MONITOR_CROSSINGS];
    let mut n = 0;
    for (gi, g) in monitors.iter().enumerate() {
        let mut ta = t0;
        let mut ga = g.value(t0, x0);
        for k in 1..=SCAN_POINTS {
            let tb = if k == SCAN_POINTS {
                t1
            } else {
                t0 + (t1 - t0) * k as f64 / SCAN_POINTS as f64
            };
            let xb = if k == SCAN_POINTS {
                *ig.x()
            } else {
                ig.interpolate(tb)
            };
            let gb = g.value(tb, &xb);
            if g.direction().fires(ga, gb) {
                let root =
                    crate::math::roots::brent(|t| g.value(t, &ig.interpolate(t)), ta, tb, ga, gb)
                        .ok_or(IntegrateError::RootNotConverged {
                        guard: gi,
                        t_lo: ta,
                        t_hi: tb,
                    })?;
                if root.hi <= t_stop && n < MAX_MONITOR_CROSSINGS {
                    found[n] = Some(Crossing {
                        guard: gi,
                        t: root.hi,
                        x: ig.interpolate(root.hi),
                    });
                    n += 1;
                }
            }
            ta = tb;
            ga = gb;
        }
    }
    let found = &mut found[..n];
    found.sort_unstable_by(|a, b| {
        let (ta, tb) = (
            a.map_or(f64::INFINITY, |c| c.t),
            b.map_or(f64::INFINITY, |c| c.t),
        );
        ta.total_cmp(&tb)
    });
    found.iter().flatten().for_each(|c| on_monitor(*c));
    Ok(())
}

/// Scans the last step for the earliest guard crossing.
fn earliest_crossing<const N: usize>(
    ig: &DormandPrince54<N>,
    guards: &[&dyn Guard<N>],
    t0: f64,
    x0: &Vector<N>,
) -> Result<Option<Crossing<N>>, IntegrateError> {
    let t1 = ig.t();
    let mut best: Option<Crossing<N>> = None;
    for (gi, g) in guards.iter().enumerate() {
        let dir = g.direction();
        let mut ta = t0;
        let mut ga = g.value(t0, x0);
        for k in 1..=SCAN_POINTS {
            let tb = if k == SCAN_POINTS {
                t1
            } else {
                t0 + (t1 - t0) * k as f64 / SCAN_POINTS as f64
            };
            if best.is_some_and(|b| b.t <= ta) {
                break;
            }
            let xb = if k == SCAN_POINTS {
                *ig.x()
            } else {
                ig.interpolate(tb)
            };
            let gb = g.value(tb, &xb);
            if dir.fires(ga, gb) {
                let root =
                    crate::math::roots::brent(|t| g.value(t, &ig.interpolate(t)), ta, tb, ga, gb)
                        .ok_or(IntegrateError::RootNotConverged {
                        guard: gi,
                        t_lo: ta,
                        t_hi: tb,
                    })?;
                // The post-crossing end of the bracket: the guard has fired there for sure.
                let t_star = root.hi;
                if best.is_none_or(|b| t_star < b.t) {
                    best = Some(Crossing {
                        guard: gi,
                        t: t_star,
                        x: ig.interpolate(t_star),
                    });
                }
                break;
            }
            ta = tb;
            ga = gb;
        }
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Crossing as Dir, FnGuard};

    struct Harmonic;
    impl VectorField<2> for Harmonic {
        fn rhs(&self, _t: f64, x: &Vector<2>) -> Vector<2> {
            Vector::<2>::new(x[1], -x[0])
        }
    }

    #[test]
    fn locates_a_crossing_to_machine_precision_on_the_dense_output() {
        let mut ig = DormandPrince54::<2>::new(Tolerance::DEFAULT);
        ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
        let g = FnGuard {
            g: |_t: f64, x: &Vector<2>| x[0],
            direction: Dir::PositiveToNonPositive,
        };
        let Advance::Event(c) = advance(&mut ig, &Harmonic, &[&g], f64::INFINITY, 10_000).unwrap()
        else {
            panic!("no event");
        };
        assert!((c.t - std::f64::consts::FRAC_PI_2).abs() < 1e-10, "{}", c.t);
        // On the interpolant itself the root is exact to a few ulps.
        assert!(ig.interpolate(c.t)[0].abs() < 1e-15);
    }

    #[test]
    fn respects_the_direction() {
        let mut ig = DormandPrince54::<2>::new(Tolerance::DEFAULT);
        ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
        // x = cos t rises through zero first at 3π/2.
        let g = FnGuard {
            g: |_t: f64, x: &Vector<2>| x[0],
            direction: Dir::NegativeToNonNegative,
        };
        let Advance::Event(c) = advance(&mut ig, &Harmonic, &[&g], f64::INFINITY, 10_000).unwrap()
        else {
            panic!("no event");
        };
        assert!((c.t - 1.5 * std::f64::consts::PI).abs() < 1e-10);
    }

    #[test]
    fn finds_two_crossings_inside_one_step() {
        // A guard that crosses down and back up inside one large step: g = (x − 0.9)·… with the
        // oscillator forced to take a step of 1.0 s covering both zeros of cos t − cos 0.3.
        let mut ig = DormandPrince54::<2>::new(Tolerance {
            rtol: 0.1,
            atol: 0.1,
        });
        ig.set_initial_step(1.0);
        ig.init(
            &Harmonic,
            -0.5,
            Vector::<2>::new(0.5f64.cos(), 0.5f64.sin()),
        );
        let c03 = 0.3f64.cos();
        let g = FnGuard {
            g: move |_t: f64, x: &Vector<2>| x[0] - c03,
            direction: Dir::NegativeToNonNegative,
        };
        let Advance::Event(c) = advance(&mut ig, &Harmonic, &[&g], f64::INFINITY, 10_000).unwrap()
        else {
            panic!("no event");
        };
        // One step covers both zeros (−0.3 up, +0.3 down), and both ends are below the guard.
        assert_eq!(ig.last_step(), (-0.5, 0.5));
        assert!((c.t + 0.3).abs() < 1e-3, "{}", c.t);
    }

    #[test]
    fn reaches_the_target_exactly() {
        let mut ig = DormandPrince54::<2>::new(Tolerance::DEFAULT);
        ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
        let mut t = 0.0;
        for _ in 0..1000 {
            t += 1e-3;
            assert_eq!(
                advance(&mut ig, &Harmonic, &[], t, 100).unwrap(),
                Advance::Reached
            );
            assert_eq!(ig.t(), t);
        }
        assert!((ig.x()[0] - 1.0f64.cos()).abs() < 1e-10);
    }
}
