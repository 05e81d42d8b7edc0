//! Guard location: the event driver [`advance`] (and [`advance_monitored`]), which steps any
//! [`DenseIntegrator`] towards a target time and stops at the first guard crossing, located by
//! root finding on the dense output.
//!
//! Each step is scanned on [`SCAN_POINTS`] sub-intervals, so two crossings inside one step are
//! not missed (unless closer together than a sub-interval); the crossing is then located by
//! Brent's method on the dense output to machine precision. The scan runs first on the step's
//! cubic Hermite interpolant, which costs no evaluation and is exact at the ends; only a step
//! where a guard may fire gets its dense output built and scanned again (for DOP853 that saves
//! 3 of its 15 evaluations on most steps). The same driver serves the offline mode
//! (target = ∞) and the real-time mode (target = t + dt, landing exactly on it).

use super::{DenseIntegrator, IntegrateError};
use crate::math::Vector;
use crate::model::{Guard, VectorField};

/// Sub-intervals of each step on which guard signs are sampled: its two halves. A pair of
/// crossings inside one half of a step (under 3.5 ms apart for a ~7 ms stance step at the
/// marathon gait) is not seen; a single crossing always is, since the step's ends are exact.
pub const SCAN_POINTS: usize = 2;

/// A located guard crossing: which guard, when, and the state there (the direction a guard
/// fires in is [`CrossingDirection`](crate::model::CrossingDirection)).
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
/// ([`DormandPrince54`](super::DormandPrince54), [`DormandPrince853`](super::DormandPrince853)).
///
/// # Example
///
/// x = cos t falls through zero first at t = π/2:
///
/// ```
/// use quartic_gait::integrate::{Advance, DenseIntegrator, DormandPrince853, Tolerance, advance};
/// use quartic_gait::math::Vector;
/// use quartic_gait::model::{CrossingDirection, FnGuard, Guard, VectorField};
///
/// struct Harmonic;
/// impl VectorField<2> for Harmonic {
///     fn rhs(&self, _t: f64, x: &Vector<2>) -> Vector<2> {
///         Vector::<2>::new(x[1], -x[0])
///     }
/// }
///
/// let mut ig = DormandPrince853::<2>::new(Tolerance::DEFAULT);
/// ig.init(&Harmonic, 0.0, Vector::<2>::new(1.0, 0.0));
/// let x_falls_through_zero = FnGuard {
///     g: |_t: f64, x: &Vector<2>| x[0],
///     direction: CrossingDirection::PositiveToNonPositive,
/// };
/// let guards = [&x_falls_through_zero as &dyn Guard<2>];
/// let Advance::Event(c) = advance(&mut ig, &Harmonic, &guards, f64::INFINITY, 1000)? else {
///     panic!("no crossing");
/// };
/// assert_eq!(c.guard, 0);
/// assert!((c.t - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// assert_eq!(ig.t(), c.t); // rewound to the crossing, ready for a reset and `init`
/// # Ok::<(), quartic_gait::integrate::IntegrateError>(())
/// ```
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
