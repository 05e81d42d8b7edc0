//! The one drain of the real-time side: pops the loop's tick and event queues, stamps and
//! converts them, feeds a [`TelemetrySink`], and closes a `/diagnostics` window every second.
//! The node's publishing thread and the offline recording run this same code.

use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use super::convert::{event_message, finite_or_zero, tf_message, tick_messages};
use super::diagnostics::{LoopDiagnostics, Timing, diagnostics_message};
use super::sink::{TelemetrySink, TickMessages, Withheld};
use super::{IoCounters, Stamp, StampOrigin, Timebase};
use crate::ros::msg::std_msgs::Header;
use crate::rt::{EventRecord, FeedbackMode, RtStats, TickRecord};

/// What the drain needs to know that can change at run time.
#[derive(Clone, Debug, PartialEq)]
pub struct DrainSettings {
    /// `header.frame_id` of every stamped message (`world_frame`).
    pub frame: String,
    /// Whether `/tf` is published.
    pub publish_tf: bool,
    /// Whether `cmd_vel` speed regulation is on (reported in `/diagnostics`).
    pub regulating: bool,
    /// The `feedback` mode, reported in `/diagnostics` with the measured-state counters
    /// (`None`: not reported, as offline where there is no robot).
    pub feedback: Option<FeedbackMode>,
}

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
}

/// The diagnostics window, on the timebase's clock.
enum Window {
    /// Every second of steady time, with the loop's wake-up and compute histograms.
    Live {
        timing: Box<Timing>,
        start: Instant,
        next: Instant,
        /// Loop times of the window's first and last tick: with simulated time the rate is
        /// ticks per simulated second (wall time then only paces the window).
        span: Option<(f64, f64)>,
    },
    /// Every second of loop time; ticks counted after the window's start.
    Offline { ticks: u64, start: f64, next: f64 },
}

/// Drains the loop's queues into a sink.
pub struct Drain {
    samples: rtrb::Consumer<TickRecord>,
    events: rtrb::Consumer<EventRecord>,
    stats: Arc<RtStats>,
    counters: Arc<IoCounters>,
    timebase: Timebase,
    rate_hz: f64,
    hardware_id: String,
    window: Window,
    total: Option<Timing>,
    /// The ticks from one second after the first (the run after start-up).
    steady: Option<Timing>,
    steady_overruns: u64,
    startup_wake_max_ns: i64,
    /// Index and loop-clock deadline (ns) of the first tick drained.
    first: Option<(u64, i64)>,
    /// Index and loop-clock wake-up time (ns) of the last tick drained.
    last: Option<(u64, i64)>,
    contiguous: bool,
    last_sample: Option<TickRecord>,
}

impl Drain {
    /// A drain of the loop's queues; `hardware_id` names the node in `/diagnostics`.
    pub fn new(
        samples: rtrb::Consumer<TickRecord>,
        events: rtrb::Consumer<EventRecord>,
        stats: Arc<RtStats>,
        counters: Arc<IoCounters>,
        timebase: Timebase,
        rate_hz: f64,
        hardware_id: String,
    ) -> Self {
        let now = Instant::now();
        let (window, total) = match (&timebase, Timing::new()) {
            (Timebase::Live(_), Some(timing)) => (
                Window::Live {
                    timing: Box::new(timing),
                    start: now,
                    next: now + Duration::from_secs(1),
                    span: None,
                },
                Timing::new(),
            ),
            _ => (
                Window::Offline {
                    ticks: 0,
                    start: 0.0,
                    next: 1.0,
                },
                None,
            ),
        };
        Self {
            samples,
            events,
            stats,
            counters,
            timebase,
            rate_hz,
            hardware_id,
            window,
            steady: total.as_ref().and_then(|_| Timing::new()),
            total,
            steady_overruns: 0,
            startup_wake_max_ns: 0,
            first: None,
            last: None,
            contiguous: true,
            last_sample: None,
        }
    }

    /// Pops everything queued, events first, then ticks, and hands it to `sink`; closes the
    /// diagnostics window when it is due.
    pub fn drain<S: TelemetrySink>(
        &mut self,
        sink: &mut S,
        settings: &DrainSettings,
    ) -> Result<(), S::Error> {
        let frame = settings.frame.as_str();
        while let Ok(e) = self.events.pop() {
            let message = match self.timebase.stamp(e.event.t) {
                Some(stamp) => event_message(&e, stamp.time, frame).map(|m| (stamp, m)),
                None => {
                    sink.withheld(e.event.t, Withheld::NoStamp)?;
                    None
                }
            };
            sink.event(&e, message)?;
        }
        while let Ok(r) = self.samples.pop() {
            self.account(&r);
            let t = r.sample.t;
            let Some(stamp) = self.timebase.stamp(t) else {
                sink.withheld(t, Withheld::NoStamp)?;
                continue;
            };
            match tick_messages(&r, stamp.time, frame) {
                Some((leg_force, com_odom, gait_state)) => {
                    let tf = settings.publish_tf.then(|| {
                        let header = Header {
                            stamp: stamp.time,
                            frame_id: frame.to_owned(),
                        };
                        tf_message(&r, &header)
                    });
                    sink.tick(TickMessages {
                        stamp,
                        leg_force,
                        com_odom,
                        gait_state,
                        tf,
                    })?;
                }
                None => sink.withheld(t, Withheld::NonFinite)?,
            }
            if let Window::Offline { next, .. } = self.window
                && t >= next
            {
                let d = self.close_window(settings, t);
                let msg = diagnostics_message(stamp.time, &self.hardware_id, &d);
                sink.diagnostics(stamp, msg)?;
            }
        }
        if let Window::Live { next, .. } = self.window
            && Instant::now() >= next
        {
            let d = self.close_window(settings, 0.0);
            if let Some(time) = self.timebase.now() {
                let msg = diagnostics_message(time, &self.hardware_id, &d);
                let stamp = Stamp {
                    time,
                    ns: time.as_nanos(),
                };
                sink.diagnostics(stamp, msg)?;
            }
        }
        Ok(())
    }

    /// Bookkeeping of one drained tick: contiguity, the run's span, the window.
    fn account(&mut self, r: &TickRecord) {
        match &mut self.window {
            Window::Live { timing, span, .. } => {
                let t = r.sample.t;
                *span = Some(span.map_or((t, t), |(t0, _)| (t0, t)));
                if let Some((k, _)) = self.last {
                    self.contiguous &= r.k == k + 1 || RtStats::get(&self.stats.sample_drops) > 0;
                }
                // Times on the loop's clock: the deadline t_k and the wake-up that processed it.
                let deadline = (t * 1e9).round() as i64;
                let first = *self.first.get_or_insert((r.k, deadline));
                self.last = Some((r.k, deadline.saturating_add(r.lateness_ns)));
                timing.record(r);
                if let Some(total) = &mut self.total {
                    total.record(r);
                }
                if deadline - first.1 >= 1_000_000_000 {
                    if let Some(steady) = &mut self.steady {
                        steady.record(r);
                    }
                    self.steady_overruns += u64::from(r.caught_up);
                } else {
                    self.startup_wake_max_ns = self.startup_wake_max_ns.max(r.lateness_ns);
                }
            }
            Window::Offline { ticks, start, .. } => {
                if r.sample.t > *start {
                    *ticks += 1;
                }
            }
        }
        self.last_sample = Some(*r);
    }

    /// The diagnostics of the window that ends now (loop time `t` offline), and a new window.
    fn close_window(&mut self, settings: &DrainSettings, t: f64) -> LoopDiagnostics {
        let (commanded_speed, actual_speed) = self
            .last_sample
            .map(|r| (r.commanded_speed, finite_or_zero(r.sample.last_apex_speed)))
            .unwrap_or((0.0, 0.0));
        let (yaw_rate, heading) = self
            .last_sample
            .map(|r| (r.steering.yaw_rate, r.steering.heading))
            .unwrap_or((0.0, 0.0));
        let mut d = LoopDiagnostics {
            rate_hz_target: self.rate_hz,
            commanded_speed,
            actual_speed,
            speed_regulation: settings.regulating,
            overruns: RtStats::get(&self.stats.overruns),
            dropped_samples: RtStats::get(&self.stats.sample_drops),
            dropped_events: RtStats::get(&self.stats.event_drops),
            faults: RtStats::get(&self.stats.faults),
            regulated_strides: RtStats::get(&self.stats.regulated_strides),
            rejected_commands: self.counters.rejected.load(Ordering::Relaxed),
            publish_errors: self.counters.publish_errors.load(Ordering::Relaxed),
            clipped_commands: self.counters.clipped.load(Ordering::Relaxed),
            yaw_rate,
            heading,
            steered_strides: RtStats::get(&self.stats.steered_strides),
            steering_clipped: RtStats::get(&self.stats.steering_clipped),
            ..LoopDiagnostics::default()
        };
        if let Some(mode) = settings.feedback {
            let st = &self.stats;
            d.feedback = mode.name();
            d.feedback_live = RtStats::get(&st.feedback_live) == 1;
            d.feedback_stale = RtStats::get(&st.feedback_stale);
            d.measured_apexes = RtStats::get(&st.measured_apexes);
            d.measured_apex_speed = finite_or_zero(RtStats::get_f64(&st.measured_apex_speed));
            d.measured_rejected =
                std::array::from_fn(|i| self.counters.measured_rejected[i].load(Ordering::Relaxed));
            d.measured_rejected[4] += RtStats::get(&st.measured_out_of_order);
            d.measured_dropped = self.counters.measured_drops.load(Ordering::Relaxed);
            d.resyncs = RtStats::get(&st.resyncs);
            d.resync_correction = finite_or_zero(RtStats::get_f64(&st.resync_correction));
        }
        match &mut self.window {
            Window::Live {
                timing,
                start,
                next,
                span,
            } => {
                let elapsed = start.elapsed().as_secs_f64();
                let simulated = matches!(self.timebase, Timebase::Live(StampOrigin::Sim(_)));
                // Simulated time: ticks per simulated second of the window (each tick stands for
                // 1/rate_hz of it), and how fast simulated time ran against the wall clock.
                let sim_span = span
                    .take()
                    .map(|(t0, t1)| t1 - t0 + 1.0 / self.rate_hz)
                    .unwrap_or(0.0);
                let denominator = if simulated { sim_span } else { elapsed };
                d.rate_hz_achieved = if denominator > 0.0 {
                    timing.ticks as f64 / denominator
                } else {
                    0.0
                };
                if simulated {
                    d.realtime_factor = Some(if elapsed > 0.0 {
                        sim_span / elapsed
                    } else {
                        0.0
                    });
                }
                d.jitter_p50_us = Timing::us(&timing.wake, 0.5);
                d.jitter_p99_us = Timing::us(&timing.wake, 0.99);
                d.jitter_max_us = Timing::max_us(&timing.wake);
                d.compute_p50_us = Timing::us(&timing.compute, 0.5);
                d.compute_p99_us = Timing::us(&timing.compute, 0.99);
                timing.reset();
                *start = Instant::now();
                *next += Duration::from_secs(1);
                if *next < Instant::now() {
                    *next = Instant::now() + Duration::from_secs(1);
                }
            }
            Window::Offline { ticks, start, next } => {
                let elapsed = t - *start;
                d.rate_hz_achieved = if elapsed > 0.0 {
                    *ticks as f64 / elapsed
                } else {
                    0.0
                };
                *ticks = 0;
                *start = t;
                *next += 1.0;
            }
        }
        d
    }

    /// The run so far: span, rate, timing and counters.
    pub fn summary(&self) -> Summary {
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
            overruns: RtStats::get(&self.stats.overruns),
            sample_drops: RtStats::get(&self.stats.sample_drops),
            event_drops: RtStats::get(&self.stats.event_drops),
            rejected_commands: self.counters.rejected.load(Ordering::Relaxed),
            faults: RtStats::get(&self.stats.faults),
            publish_errors: self.counters.publish_errors.load(Ordering::Relaxed),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::running::RunningParams;
    use crate::rt::{Capacities, ResetPoint, rt_pair};

    /// Counts what it is given; publishes nothing.
    #[derive(Default)]
    struct Count(u64);

    impl TelemetrySink for Count {
        type Error = std::convert::Infallible;
        fn tick(&mut self, _: TickMessages) -> Result<(), Self::Error> {
            self.0 += 1;
            Ok(())
        }
        fn event(
            &mut self,
            _: &EventRecord,
            _: Option<(Stamp, crate::ros::msg::quartic_gait::GaitEvent)>,
        ) -> Result<(), Self::Error> {
            Ok(())
        }
        fn diagnostics(
            &mut self,
            _: Stamp,
            _: crate::ros::msg::diagnostic_msgs::DiagnosticArray,
        ) -> Result<(), Self::Error> {
            Ok(())
        }
        fn withheld(&mut self, _: f64, _: Withheld) -> Result<(), Self::Error> {
            Ok(())
        }
    }

    /// A loop that starts 30 ms late (its first wake-up catches up ticks 0–30, as after a slow
    /// `mlockall`) and then keeps every deadline, drained all at once (a publishing thread held
    /// up): the mean rate is the loop's, 1000 Hz to the tick, not the drain's; the start-up's
    /// lateness and caught-up ticks are reported apart from the rest.
    #[test]
    fn the_mean_rate_is_timed_by_the_loop_and_start_up_is_reported_apart() {
        let start = ResetPoint::limit_cycle(RunningParams::marathon()).expect("limit cycle");
        let (mut core, io) =
            rt_pair(start, start.speed, 1000.0, Capacities::default()).expect("loop");
        assert_eq!(core.run_due(core.deadline_ns(30)), 31);
        for k in 31..=3000 {
            assert_eq!(core.run_due(core.deadline_ns(k)), 1);
        }
        let mut drain = Drain::new(
            io.samples,
            io.events,
            io.stats,
            Arc::new(IoCounters::default()),
            Timebase::Live(StampOrigin::Fixed(0)),
            1000.0,
            "test".into(),
        );
        let mut sink = Count::default();
        let settings = DrainSettings {
            frame: "odom".into(),
            publish_tf: false,
            regulating: false,
            feedback: None,
        };
        let Ok(()) = drain.drain(&mut sink, &settings);
        assert_eq!(sink.0, 3001);
        let s = drain.summary();
        assert_eq!(s.ticks, 3001);
        assert!(s.contiguous);
        assert_eq!(s.elapsed_s, 3.0);
        assert_eq!(s.mean_rate_hz, 1000.0);
        assert_eq!((s.overruns, s.steady_overruns), (30, 0));
        assert_eq!(s.startup_wake_max_us, 30_000.0);
        assert!((s.wake_max_us - 30_000.0).abs() < 30.0, "{}", s.wake_max_us);
        assert_eq!((s.steady_wake_p99_us, s.steady_wake_max_us), (0.001, 0.001));
    }
}
