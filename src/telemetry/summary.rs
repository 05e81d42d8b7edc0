//! What a live run reports at its end ([`Summary`]: the node prints it as `QG_SUMMARY`, the
//! benchmark reads it), and the run's bookkeeping behind it (`RunTiming`), all on the loop's
//! own clock: the publishing thread's times would make a drain held up at the start look like
//! a rate above target.

use std::sync::atomic::Ordering;

use super::IoCounters;
use super::diagnostics::Timing;
use crate::rt::{RtStats, TickRecord};

/// What a run reports at its end (the node prints it; the benchmark reads it).
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Summary {
    /// Ticks drained over the run.
    pub ticks: u64,
    /// Loop-clock seconds from the first drained tick's deadline to the wake-up that processed
    /// the last one (the loop's own clock, not the publishing thread's: a drain held up at the
    /// start would otherwise shorten the span and report more than the rate).
    pub elapsed_s: f64,
    /// Mean tick rate (ticks − 1) / elapsed (Hz): below `rate_hz` only if the loop fell behind
    /// its deadlines by the end of the run.
    pub mean_rate_hz: f64,
    /// Whether every tick index from the first to the last was seen (nothing skipped).
    pub contiguous: bool,
    /// Wake-up lateness p50 (µs).
    pub wake_p50_us: f64,
    /// Wake-up lateness p99 (µs).
    pub wake_p99_us: f64,
    /// Wake-up lateness max (µs).
    pub wake_max_us: f64,
    /// Wake-up lateness p99 after start-up: ticks from one second after the first (µs).
    pub steady_wake_p99_us: f64,
    /// Wake-up lateness max after start-up (µs).
    pub steady_wake_max_us: f64,
    /// Wake-up lateness max in the first second of ticks, start-up included (µs).
    pub startup_wake_max_us: f64,
    /// Caught-up ticks after start-up (part of `overruns`).
    pub steady_overruns: u64,
    /// Compute-and-hand-off time p50 (µs).
    pub compute_p50_us: f64,
    /// Compute-and-hand-off time p99 (µs).
    pub compute_p99_us: f64,
    /// Overruns (caught-up ticks).
    pub overruns: u64,
    /// Samples dropped by the loop's queue.
    pub sample_drops: u64,
    /// Events dropped.
    pub event_drops: u64,
    /// Rejected commands.
    pub rejected_commands: u64,
    /// Faults (falls, model errors).
    pub faults: u64,
    /// Publish calls that failed.
    pub publish_errors: u64,
    /// Times the loop thread took the ticks over from a late publishing thread (`rt::shared`).
    pub watchdog_takeovers: u64,
}

/// The ticks after this much loop time from the first are the run after start-up.
const STARTUP_NS: i64 = 1_000_000_000;

/// A live run's timing so far: its span on the loop clock, contiguity, the wake-up and
/// compute histograms over the whole run and after start-up.
pub(crate) struct RunTiming {
    total: Option<Timing>,
    /// The ticks from [`STARTUP_NS`] after the first (the run after start-up).
    steady: Option<Timing>,
    steady_overruns: u64,
    startup_wake_max_ns: i64,
    /// Index and loop-clock deadline (ns) of the first tick.
    first: Option<(u64, i64)>,
    /// Index and loop-clock wake-up time (ns) of the last tick.
    last: Option<(u64, i64)>,
    contiguous: bool,
}

impl RunTiming {
    pub fn new() -> Self {
        Self {
            total: Timing::new(),
            steady: Timing::new(),
            steady_overruns: 0,
            startup_wake_max_ns: 0,
            first: None,
            last: None,
            contiguous: true,
        }
    }

    /// Adds one drained tick; `dropped` says whether the loop's queue has dropped samples (a
    /// gap in the indices is then a drop, reported as such, not a skipped tick).
    pub fn record(&mut self, r: &TickRecord, dropped: bool) {
        if let Some((k, _)) = self.last {
            self.contiguous &= r.k == k + 1 || dropped;
        }
        // Times on the loop's clock: the deadline t_k and the wake-up that processed it.
        let deadline = Self::deadline_ns(r);
        let first = *self.first.get_or_insert((r.k, deadline));
        self.last = Some((r.k, Self::wake_ns(r)));
        if let Some(total) = &mut self.total {
            total.record(r);
        }
        if deadline - first.1 >= STARTUP_NS {
            if let Some(steady) = &mut self.steady {
                steady.record(r);
            }
            self.steady_overruns += u64::from(r.caught_up);
        } else {
            self.startup_wake_max_ns = self.startup_wake_max_ns.max(r.lateness_ns);
        }
    }

    /// The loop-clock deadline t_k of a tick (ns).
    pub fn deadline_ns(r: &TickRecord) -> i64 {
        (r.sample.t * 1e9).round() as i64
    }

    /// The loop-clock time of the wake-up that processed a tick (ns).
    pub fn wake_ns(r: &TickRecord) -> i64 {
        Self::deadline_ns(r).saturating_add(r.lateness_ns)
    }

    /// The run so far, with the loop's and the I/O side's counters.
    pub fn summary(&self, stats: &RtStats, counters: &IoCounters) -> Summary {
        let (ticks, elapsed_s) = match (self.first, self.last) {
            (Some((k0, t0)), Some((k1, t1))) => (k1 - k0 + 1, (t1 - t0) as f64 / 1e9),
            _ => (0, 0.0),
        };
        let q = |f: fn(&Timing) -> f64| self.total.as_ref().map_or(0.0, f);
        let qs = |f: fn(&Timing) -> f64| self.steady.as_ref().map_or(0.0, f);
        Summary {
            ticks,
            elapsed_s,
            mean_rate_hz: if elapsed_s > 0.0 {
                (ticks.saturating_sub(1)) as f64 / elapsed_s
            } else {
                0.0
            },
            contiguous: self.contiguous,
            wake_p50_us: q(|t| Timing::us(&t.wake, 0.5)),
            wake_p99_us: q(|t| Timing::us(&t.wake, 0.99)),
            wake_max_us: q(|t| Timing::max_us(&t.wake)),
            steady_wake_p99_us: qs(|t| Timing::us(&t.wake, 0.99)),
            steady_wake_max_us: qs(|t| Timing::max_us(&t.wake)),
            startup_wake_max_us: self.startup_wake_max_ns as f64 / 1e3,
            steady_overruns: self.steady_overruns,
            compute_p50_us: q(|t| Timing::us(&t.compute, 0.5)),
            compute_p99_us: q(|t| Timing::us(&t.compute, 0.99)),
            overruns: RtStats::get(&stats.overruns),
            sample_drops: RtStats::get(&stats.sample_drops),
            event_drops: RtStats::get(&stats.event_drops),
            rejected_commands: counters.rejected.load(Ordering::Relaxed),
            faults: RtStats::get(&stats.faults),
            publish_errors: counters.publish_errors.load(Ordering::Relaxed),
            watchdog_takeovers: RtStats::get(&stats.watchdog_takeovers),
        }
    }
}
