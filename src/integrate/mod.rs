//! Integrators for hybrid systems: adaptive Dormand–Prince methods with dense output — 5(4)
//! ([`DormandPrince54`]) and 8(5,3) ([`DormandPrince853`]) — and guard location by root finding
//! on that dense output.
//!
//! [`advance`] takes integrator steps towards a target time and stops at the first guard
//! crossing in the guard's direction; it works with any [`DenseIntegrator`]. Each step is scanned
//! on [`SCAN_POINTS`] sub-intervals, so two crossings inside one step are not missed (unless
//! closer together than a sub-interval); the crossing is then located by Brent's method on the
//! dense output to machine precision. The scan runs first on the step's cubic Hermite
//! interpolant, which costs no evaluation and is exact at the ends; only a step where a guard
//! may fire gets its dense output built and scanned again (for DOP853 that saves 3 of its 15
//! evaluations on most steps). The same driver serves the offline mode (target = ∞) and the
//! real-time mode (target = t + dt, landing exactly on it).

use crate::math::Vector;
use crate::model::{Guard, VectorField};

pub mod dop853;
pub mod dopri5;

pub use dop853::DormandPrince853;
pub use dopri5::{DormandPrince54, Stats, Tolerance};

/// An adaptive one-step integrator with dense output on its last step: what [`advance`] needs.
///
/// After a successful [`step`](Self::step) the solution is at [`t`](Self::t) and
/// [`interpolate`](Self::interpolate) covers `[t_prev, t]`, exactly at both ends; after
/// [`rewind_to`](Self::rewind_to) the dense output of that step stays valid.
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

/// Implements [`DenseIntegrator`] for a Runge–Kutta integrator type by forwarding every method
/// to the type's inherent method of the same name (so both read the same).
macro_rules! forward_dense_integrator {
    ($ty:ident) => {
        impl<const N: usize> $crate::integrate::DenseIntegrator<N> for $ty<N> {
            fn init<S: VectorField<N>>(&mut self, sys: &S, t0: f64, x0: Vector<N>) {
                $ty::init(self, sys, t0, x0)
            }
            fn step<S: VectorField<N>>(
                &mut self,
                sys: &S,
                t_end: f64,
            ) -> Result<(), $crate::integrate::IntegrateError> {
                $ty::step(self, sys, t_end)
            }
            fn t(&self) -> f64 {
                $ty::t(self)
            }
            fn t_prev(&self) -> f64 {
                $ty::t_prev(self)
            }
            fn x(&self) -> &Vector<N> {
                $ty::x(self)
            }
            fn prepare_dense<S: VectorField<N>>(&mut self, sys: &S) {
                $ty::prepare_dense(self, sys)
            }
            fn interpolate(&self, t: f64) -> Vector<N> {
                $ty::interpolate(self, t)
            }
            fn hermite(&self, t: f64) -> Vector<N> {
                $ty::hermite(self, t)
            }
            fn rewind_to(&mut self, t: f64) -> Vector<N> {
                $ty::rewind_to(self, t)
            }
            fn last_step(&self) -> (f64, f64) {
                $ty::last_step(self)
            }
            fn stats(&self) -> $crate::integrate::Stats {
                $ty::stats(self)
            }
        }
    };
}
pub(crate) use forward_dense_integrator;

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

/// The RMS norm of `v` scaled component-wise by `scale` (the step-size controllers' norm).
fn rms<const N: usize>(v: &Vector<N>, scale: &Vector<N>) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let r = v[i] / scale[i];
        s += r * r;
    }
    (s / N as f64).sqrt()
}

/// Sub-intervals of each step on which guard signs are sampled: its two halves. A pair of
/// crossings inside one half of a step (under 3.5 ms apart for a ~7 ms stance step at the
/// marathon gait) is not seen; a single crossing always is, since the step's ends are exact.
pub const SCAN_POINTS: usize = 2;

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

/// Guards whose values at the end of one step are kept as the start values of the next one
/// (more guards are simply re-evaluated at each step's start).
const MAX_CACHED_GUARDS: usize = 8;

/// Integrates until `t_end` or the earliest crossing of one of `guards`, whichever is first.
///
/// Crossings are searched on (t_prev, t] of each step; the earliest over all guards wins.
/// Pass `t_end = f64::INFINITY` for the offline mode. Works with any [`DenseIntegrator`]
/// ([`DormandPrince54`], [`DormandPrince853`]).
pub fn advance<const N: usize, I: DenseIntegrator<N>, S: VectorField<N>>(
    ig: &mut I,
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
/// `monitors` there. A monitor is looked for on a step when its value changes sign between the
/// step's ends (or when a guard fires on that step), so two monitor crossings closer together
/// than one step may go unreported.
pub fn advance_monitored<const N: usize, I: DenseIntegrator<N>, S: VectorField<N>>(
    ig: &mut I,
    sys: &S,
    guards: &[&dyn Guard<N>],
    monitors: &[&dyn Guard<N>],
    on_monitor: &mut dyn FnMut(Crossing<N>),
    t_end: f64,
    max_steps: usize,
) -> Result<Advance<N>, IntegrateError> {
    if ig.t() >= t_end {
        return Ok(Advance::Reached);
    }
    // Guard and monitor values at the start of the current step: those at the end of the
    // previous step (same time, same state), so each is evaluated once per sample point.
    let cache = guards.len() <= MAX_CACHED_GUARDS && monitors.len() <= MAX_CACHED_GUARDS;
    let mut g_start = [0.0; MAX_CACHED_GUARDS];
    let mut m_start = [0.0; MAX_CACHED_GUARDS];
    if cache {
        evaluate_at(guards, &mut g_start, ig.t(), ig.x());
        evaluate_at(monitors, &mut m_start, ig.t(), ig.x());
    }
    for _ in 0..max_steps {
        if ig.t() >= t_end {
            return Ok(Advance::Reached);
        }
        let t0 = ig.t();
        let x0 = *ig.x();
        ig.step(sys, t_end)?;
        if guards.is_empty() && monitors.is_empty() {
            continue;
        }
        // A cheap pre-scan on the Hermite interpolant: a step on which nothing changes sign
        // needs no dense output. Its ends are exact, so a single crossing is never missed.
        if cache {
            let quick = StepSamples::of(ig, t0, &x0, I::hermite);
            let (gs, ms) = (&mut g_start[..guards.len()], &mut m_start[..monitors.len()]);
            if !quick.may_fire(guards, monitors, gs, ms) {
                continue;
            }
            // The pre-scan has moved on to the step's end values: back to its start.
            evaluate_at(guards, gs, t0, &x0);
            evaluate_at(monitors, ms, t0, &x0);
        }
        ig.prepare_dense(sys);
        let samples = StepSamples::of(ig, t0, &x0, I::interpolate);
        let stop = if guards.is_empty() {
            None
        } else {
            let start = cache.then_some(&mut g_start[..guards.len()]);
            earliest_crossing(ig, guards, &samples, start)?
        };
        if !monitors.is_empty() {
            let start = cache.then_some(&mut m_start[..monitors.len()]);
            report_monitors(
                ig,
                monitors,
                &samples,
                start,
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

/// The guard-scan samples of one step: its two ends and `SCAN_POINTS − 1` interior points of
/// an interpolant (the dense output, or the cheap Hermite one), shared by all guards and monitors.
struct StepSamples<const N: usize> {
    ts: [f64; SCAN_POINTS + 1],
    xs: [Vector<N>; SCAN_POINTS + 1],
}

impl<const N: usize> StepSamples<N> {
    fn of<I: DenseIntegrator<N>>(
        ig: &I,
        t0: f64,
        x0: &Vector<N>,
        interpolant: impl Fn(&I, f64) -> Vector<N>,
    ) -> Self {
        let t1 = ig.t();
        let mut ts = [t1; SCAN_POINTS + 1];
        let mut xs = [*ig.x(); SCAN_POINTS + 1];
        ts[0] = t0;
        xs[0] = *x0;
        for k in 1..SCAN_POINTS {
            ts[k] = t0 + (t1 - t0) * k as f64 / SCAN_POINTS as f64;
            xs[k] = interpolant(ig, ts[k]);
        }
        Self { ts, xs }
    }

    /// Whether a guard fires between these samples, or a monitor between the step's ends, from
    /// the start values in `g_start` / `m_start`, which are overwritten on the way with the
    /// values at the step's end (so they are the next step's start values when nothing fires).
    fn may_fire(
        &self,
        guards: &[&dyn Guard<N>],
        monitors: &[&dyn Guard<N>],
        g_start: &mut [f64],
        m_start: &mut [f64],
    ) -> bool {
        // Guards on every sub-interval.
        for (g, start) in guards.iter().zip(g_start.iter_mut()) {
            let dir = g.direction();
            let mut ga = *start;
            for k in 1..=SCAN_POINTS {
                let gb = g.value(self.ts[k], &self.xs[k]);
                if dir.fires(ga, gb) {
                    return true;
                }
                ga = gb;
            }
            *start = ga;
        }
        // Monitors between the step's ends.
        let (t1, x1) = (self.ts[SCAN_POINTS], &self.xs[SCAN_POINTS]);
        for (g, start) in monitors.iter().zip(m_start.iter_mut()) {
            let gb = g.value(t1, x1);
            if g.direction().fires(*start, gb) {
                return true;
            }
            *start = gb;
        }
        false
    }
}

/// Sets `values` to the values of `guards` at (t, x).
fn evaluate_at<const N: usize>(
    guards: &[&dyn Guard<N>],
    values: &mut [f64],
    t: f64,
    x: &Vector<N>,
) {
    for (v, g) in values.iter_mut().zip(guards) {
        *v = g.value(t, x);
    }
}

/// Locates a crossing of guard `g` (index `gi`) bracketed by [ta, tb] on the dense output, to
/// machine precision; returns it at the post-crossing end of the final bracket (where the guard
/// has fired for sure, so a scan restarted there never finds it again).
fn locate<const N: usize, I: DenseIntegrator<N>>(
    ig: &I,
    g: &dyn Guard<N>,
    gi: usize,
    (ta, tb): (f64, f64),
    (ga, gb): (f64, f64),
) -> Result<Crossing<N>, IntegrateError> {
    let root = crate::math::roots::brent(|t| g.value(t, &ig.interpolate(t)), ta, tb, ga, gb)
        .ok_or(IntegrateError::RootNotConverged {
            guard: gi,
            t_lo: ta,
            t_hi: tb,
        })?;
    Ok(Crossing {
        guard: gi,
        t: root.hi,
        x: ig.interpolate(root.hi),
    })
}

/// Finds every monitor crossing on (t0, t_stop] of the last step (one per sub-interval) and
/// reports them in time order. `start` as for [`earliest_crossing`].
fn report_monitors<const N: usize, I: DenseIntegrator<N>>(
    ig: &I,
    monitors: &[&dyn Guard<N>],
    samples: &StepSamples<N>,
    mut start: Option<&mut [f64]>,
    t_stop: f64,
    on_monitor: &mut dyn FnMut(Crossing<N>),
) -> Result<(), IntegrateError> {
    let (ts, xs) = (&samples.ts, &samples.xs);
    let mut found = [None::<Crossing<N>>; MAX_MONITOR_CROSSINGS];
    let mut n = 0;
    for (gi, g) in monitors.iter().enumerate() {
        let mut ga = match &start {
            Some(v) => v[gi],
            None => g.value(ts[0], &xs[0]),
        };
        for k in 1..=SCAN_POINTS {
            if ts[k - 1] >= t_stop {
                break;
            }
            let gb = g.value(ts[k], &xs[k]);
            if k == SCAN_POINTS
                && let Some(v) = start.as_deref_mut()
            {
                v[gi] = gb;
            }
            if g.direction().fires(ga, gb) {
                let c = locate(ig, *g, gi, (ts[k - 1], ts[k]), (ga, gb))?;
                if c.t <= t_stop && n < MAX_MONITOR_CROSSINGS {
                    found[n] = Some(c);
                    n += 1;
                }
            }
            ga = gb;
        }
    }
    let found = &mut found[..n];
    found.sort_unstable_by(|a, b| {
        let key = |c: &Option<Crossing<N>>| c.map_or(f64::INFINITY, |c| c.t);
        key(a).total_cmp(&key(b))
    });
    found.iter().flatten().for_each(|c| on_monitor(*c));
    Ok(())
}

/// Scans the last step for the earliest guard crossing.
///
/// The sample states (the step's ends and its `SCAN_POINTS − 1` interior points on the dense
/// output) are computed once and shared by all guards. `start` holds the guards' values at
/// (t0, x0) if known; when no crossing is found it is overwritten with their values at the
/// step's end, the next step's start.
fn earliest_crossing<const N: usize, I: DenseIntegrator<N>>(
    ig: &I,
    guards: &[&dyn Guard<N>],
    samples: &StepSamples<N>,
    mut start: Option<&mut [f64]>,
) -> Result<Option<Crossing<N>>, IntegrateError> {
    let (ts, xs) = (&samples.ts, &samples.xs);
    let mut best: Option<Crossing<N>> = None;
    for (gi, g) in guards.iter().enumerate() {
        let dir = g.direction();
        let mut ga = match &start {
            Some(v) => v[gi],
            None => g.value(ts[0], &xs[0]),
        };
        for k in 1..=SCAN_POINTS {
            let (ta, tb) = (ts[k - 1], ts[k]);
            if best.is_some_and(|b| b.t <= ta) {
                break;
            }
            let gb = g.value(tb, &xs[k]);
            if k == SCAN_POINTS
                && let Some(v) = start.as_deref_mut()
            {
                v[gi] = gb;
            }
            if dir.fires(ga, gb) {
                let c = locate(ig, *g, gi, (ta, tb), (ga, gb))?;
                if best.is_none_or(|b| c.t < b.t) {
                    best = Some(c);
                }
                break;
            }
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

    /// The accuracy and event-location tests, run for each integrator: `$order` is the method's
    /// order, `$ten_periods` its error bound after ten periods at rtol 1e-11, and fixed steps of
    /// `$h` and `$h`/2 over `$t_end` show the order.
    macro_rules! integrator_tests {
        ($name:ident, $ty:ident, order: $order:expr, ten_periods: $ten_periods:expr,
         h: $h:expr, t_end: $t_end:expr) => {
            mod $name {
                use super::*;
                type Ig = $ty<2>;

                #[test]
                fn harmonic_oscillator_over_ten_periods() {
                    let mut ig = Ig::new(Tolerance {
                        rtol: 1e-11,
                        atol: 1e-12,
                    });
                    ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
                    let t_end = 20.0 * std::f64::consts::PI;
                    while ig.t() < t_end {
                        ig.step(&Harmonic, t_end).unwrap();
                    }
                    assert_eq!(ig.t(), t_end);
                    assert!(
                        (ig.x()[0] - 1.0).abs() < $ten_periods,
                        "{}",
                        ig.x()[0] - 1.0
                    );
                    assert!(ig.x()[1].abs() < $ten_periods, "{}", ig.x()[1]);
                }

                #[test]
                fn dense_output_matches_the_exact_solution_inside_steps() {
                    let mut ig = Ig::new(Tolerance {
                        rtol: 1e-10,
                        atol: 1e-12,
                    });
                    ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
                    let mut worst: f64 = 0.0;
                    while ig.t() < 6.0 {
                        ig.step(&Harmonic, 6.0).unwrap();
                        ig.prepare_dense(&Harmonic);
                        for k in 0..=10 {
                            let t = ig.t_prev() + (ig.t() - ig.t_prev()) * k as f64 / 10.0;
                            let x = ig.interpolate(t);
                            worst = worst
                                .max((x[0] - t.cos()).abs())
                                .max((x[1] + t.sin()).abs());
                        }
                        // The interpolant is exact at both ends of the step.
                        assert_eq!(ig.interpolate(ig.t()), *ig.x());
                        let (t0, t1) = ig.last_step();
                        assert_eq!(t1, ig.t());
                        assert!(t0 < t1);
                    }
                    assert!(worst < 1e-9, "dense output error {worst}");
                }

                #[test]
                fn error_ratio_shows_the_order() {
                    // Fixed steps (h_max, loose tolerance): halving h divides the global error
                    // by about 2^order.
                    let run = |h: f64| {
                        let mut ig = Ig::new(Tolerance {
                            rtol: 1.0,
                            atol: 1.0,
                        });
                        ig.set_max_step(h);
                        ig.set_initial_step(h);
                        ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
                        while ig.t() < $t_end {
                            ig.step(&Harmonic, $t_end).unwrap();
                        }
                        assert_eq!(ig.stats().accepted as f64, ($t_end / h).round());
                        (ig.x()[0] - f64::cos($t_end)).abs()
                    };
                    let ratio = run($h) / run($h / 2.0);
                    assert!(
                        (ratio.log2() - $order).abs() < 0.5,
                        "observed order {}",
                        ratio.log2()
                    );
                }

                #[test]
                fn locates_a_crossing_to_machine_precision_on_the_dense_output() {
                    let mut ig = Ig::new(Tolerance::DEFAULT);
                    ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
                    let g = FnGuard {
                        g: |_t: f64, x: &Vector<2>| x[0],
                        direction: Dir::PositiveToNonPositive,
                    };
                    let Advance::Event(c) =
                        advance(&mut ig, &Harmonic, &[&g], f64::INFINITY, 10_000).unwrap()
                    else {
                        panic!("no event");
                    };
                    assert!((c.t - std::f64::consts::FRAC_PI_2).abs() < 1e-10, "{}", c.t);
                    // On the interpolant itself the root is exact to a few ulps.
                    assert!(ig.interpolate(c.t)[0].abs() < 1e-15);
                }

                #[test]
                fn respects_the_direction() {
                    let mut ig = Ig::new(Tolerance::DEFAULT);
                    ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
                    // x = cos t rises through zero first at 3π/2.
                    let g = FnGuard {
                        g: |_t: f64, x: &Vector<2>| x[0],
                        direction: Dir::NegativeToNonNegative,
                    };
                    let Advance::Event(c) =
                        advance(&mut ig, &Harmonic, &[&g], f64::INFINITY, 10_000).unwrap()
                    else {
                        panic!("no event");
                    };
                    assert!((c.t - 1.5 * std::f64::consts::PI).abs() < 1e-10);
                }

                #[test]
                fn finds_two_crossings_inside_one_step() {
                    // A guard that crosses down and back up inside one large step: the oscillator
                    // forced to take a step of 1.0 s covering both zeros of cos t − cos 0.3.
                    let mut ig = Ig::new(Tolerance {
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
                    let Advance::Event(c) =
                        advance(&mut ig, &Harmonic, &[&g], f64::INFINITY, 10_000).unwrap()
                    else {
                        panic!("no event");
                    };
                    // One step covers both zeros (−0.3 up, +0.3 down), and both ends are below the guard.
                    assert_eq!(ig.last_step(), (-0.5, 0.5));
                    assert!((c.t + 0.3).abs() < 1e-3, "{}", c.t);
                }

                #[test]
                fn reaches_the_target_exactly() {
                    let mut ig = Ig::new(Tolerance::DEFAULT);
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
        };
    }

    integrator_tests!(dopri5, DormandPrince54, order: 5.0, ten_periods: 1e-9, h: 0.1, t_end: 2.0);
    integrator_tests!(dop853, DormandPrince853, order: 8.0, ten_periods: 1e-10, h: 0.4, t_end: 8.0);

    #[test]
    fn shared_samples_find_crossings_of_several_guards_in_one_step() {
        // Two guards crossing in the same step: the earliest wins, whatever the guard order,
        // and both methods agree on it to the dense-output accuracy.
        for order in [[0usize, 1], [1, 0]] {
            let g_a = FnGuard {
                g: |_t: f64, x: &Vector<2>| x[0] - 0.5,
                direction: Dir::PositiveToNonPositive,
            };
            let g_b = FnGuard {
                g: |_t: f64, x: &Vector<2>| x[0] - 0.4,
                direction: Dir::PositiveToNonPositive,
            };
            let both: [&dyn Guard<2>; 2] = [&g_a, &g_b];
            let guards = [both[order[0]], both[order[1]]];
            let tol = Tolerance {
                rtol: 1e-12,
                atol: 1e-12,
            };
            let mut ig5 = DormandPrince54::<2>::new(tol);
            let mut ig8 = DormandPrince853::<2>::new(tol);
            ig5.set_initial_step(1.5);
            ig8.set_initial_step(1.5);
            ig5.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
            ig8.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
            let Advance::Event(c8) =
                advance(&mut ig8, &Harmonic, &guards, f64::INFINITY, 10_000).unwrap()
            else {
                panic!("no event");
            };
            let Advance::Event(c5) =
                advance(&mut ig5, &Harmonic, &guards, f64::INFINITY, 10_000).unwrap()
            else {
                panic!("no event");
            };
            // cos t = 0.5 at t = π/3 comes before cos t = 0.4.
            assert_eq!(c8.guard, order.iter().position(|&o| o == 0).unwrap());
            assert_eq!(c5.guard, c8.guard);
            assert!(
                (c8.t - std::f64::consts::FRAC_PI_3).abs() < 1e-11,
                "{}",
                c8.t
            );
            assert!((c5.t - c8.t).abs() < 1e-9);
            assert_eq!(ig8.t(), c8.t);
        }
    }

    #[test]
    fn an_event_at_the_end_of_a_step_fires_once() {
        // The guard t − 1 = 0 is met exactly at the end of a step landing on t_end = 1: it
        // fires there ((t_prev, t] includes t), and not again from the next step's start.
        let g = FnGuard {
            g: |t: f64, _x: &Vector<2>| t - 1.0,
            direction: Dir::NegativeToNonNegative,
        };
        let mut ig = DormandPrince853::<2>::new(Tolerance::DEFAULT);
        ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
        let Advance::Event(c) = advance(&mut ig, &Harmonic, &[&g], 1.0, 10_000).unwrap() else {
            panic!("no event");
        };
        assert_eq!(c.t, 1.0);
        assert_eq!(c.x, *ig.x());
        ig.init(&Harmonic, c.t, c.x);
        assert_eq!(
            advance(&mut ig, &Harmonic, &[&g], 2.0, 10_000).unwrap(),
            Advance::Reached
        );
    }
}
