//! The one drain of the real-time side: pops the loop's tick and event queues, stamps and
//! converts them, feeds a [`TelemetrySink`], and closes a `/diagnostics` window every second.
//! The node's publishing thread and the offline recording run this same code.

use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use super::convert::{event_message, finite_or_zero, tf_message, tick_messages};
use super::diagnostics::{LoopDiagnostics, Timing, diagnostics_message};
use super::sink::{TelemetrySink, TickMessages, Withheld};
use super::summary::{RunTiming, Summary};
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

/// The diagnostics window, on the timebase's clock.
enum Window {
    /// Every second of steady time, with the loop's wake-up and compute histograms.
    Live {
        timing: Box<Timing>,
        start: Instant,
        next: Instant,
        /// Loop-clock time (ns) the window's ticks are counted from: the wake-up of the last
        /// tick of the window before, or one period before the first tick's deadline. The rate
        /// is ticks per second of the loop's clock (simulated time with `/clock`); the wall
        /// clock only paces the window, so a publishing thread held up does not move the rate.
        from_ns: Option<i64>,
        /// Loop-clock wake-up (ns) of the window's last tick.
        to_ns: Option<i64>,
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
    /// The whole run's timing (live runs only).
    run: Option<RunTiming>,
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
        let (window, run) = match (&timebase, Timing::new()) {
            (Timebase::Live(_), Some(timing)) => (
                Window::Live {
                    timing: Box::new(timing),
                    start: now,
                    next: now + Duration::from_secs(1),
                    from_ns: None,
                    to_ns: None,
                },
                Some(RunTiming::new()),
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
            run,
            last_sample: None,
        }
    }

    /// Whether the loop has queued a tick or an event since the last [`Self::drain`].
    pub fn queued(&self) -> bool {
        !self.samples.is_empty() || !self.events.is_empty()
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

    /// Bookkeeping of one drained tick: the run, the window.
    fn account(&mut self, r: &TickRecord) {
        match &mut self.window {
            Window::Live {
                timing,
                from_ns,
                to_ns,
                ..
            } => {
                // The window of the first tick starts one period before its deadline.
                let rate_hz = self.rate_hz;
                from_ns.get_or_insert_with(|| {
                    RunTiming::deadline_ns(r) - (1e9 / rate_hz).round() as i64
                });
                *to_ns = Some(RunTiming::wake_ns(r));
                timing.record(r);
                if let Some(run) = &mut self.run {
                    run.record(r, RtStats::get(&self.stats.sample_drops) > 0);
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
            watchdog_takeovers: RtStats::get(&self.stats.watchdog_takeovers),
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
                from_ns,
                to_ns,
            } => {
                let elapsed = start.elapsed().as_secs_f64();
                // The loop-clock span of the window's ticks; the next window counts from its end
                // (a window without ticks leaves it, so the next one spans the gap).
                let span = match (*from_ns, *to_ns) {
                    (Some(from), Some(to)) if timing.ticks > 0 => {
                        *from_ns = Some(to);
                        (to - from) as f64 / 1e9
                    }
                    _ => 0.0,
                };
                d.rate_hz_achieved = if span > 0.0 {
                    timing.ticks as f64 / span
                } else {
                    0.0
                };
                if matches!(self.timebase, Timebase::Live(StampOrigin::Sim(_))) {
                    // How fast simulated time ran against the wall clock.
                    d.realtime_factor = Some(if elapsed > 0.0 { span / elapsed } else { 0.0 });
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

    /// The run so far: span, rate, timing and counters (zero offline: no loop clock).
    pub fn summary(&self) -> Summary {
        self.run
            .as_ref()
            .map(|run| run.summary(&self.stats, &self.counters))
            .unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::running::RunningParams;
    use crate::rt::{Capacities, ResetPoint, rt_pair};

    /// Counts what it is given and keeps each window's `rate_hz_achieved`; publishes nothing.
    #[derive(Default)]
    struct Count(u64, Vec<f64>);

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
            m: crate::ros::msg::diagnostic_msgs::DiagnosticArray,
        ) -> Result<(), Self::Error> {
            let rate = m.status[0]
                .values
                .iter()
                .find(|kv| kv.key == "rate_hz_achieved");
            self.1
                .extend(rate.and_then(|kv| kv.value.parse::<f64>().ok()));
            Ok(())
        }
        fn withheld(&mut self, _: f64, _: Withheld) -> Result<(), Self::Error> {
            Ok(())
        }
    }

    /// A live drain of the loop's queues at 1 kHz.
    fn live_drain(io: crate::rt::RtIo) -> Drain {
        Drain::new(
            io.samples,
            io.events,
            io.stats,
            Arc::new(IoCounters::default()),
            Timebase::Live(StampOrigin::Fixed(0)),
            1000.0,
            "test".into(),
        )
    }

    fn settings() -> DrainSettings {
        DrainSettings {
            frame: "odom".into(),
            publish_tf: false,
            regulating: false,
            feedback: None,
        }
    }

    /// `/diagnostics`' rate is ticks per second of the loop's clock: a window drained 50 ms late
    /// by the publishing thread still reports the 1000 Hz the loop kept, and a loop that falls
    /// 100 ms behind over the next window reports 1000 ticks in 1.1 s. (The wall clock only
    /// decides when a window closes, hence the sleeps; no value depends on them.)
    #[test]
    fn the_diagnostics_rate_is_timed_by_the_loop() {
        let start = ResetPoint::limit_cycle(RunningParams::marathon()).expect("limit cycle");
        let (mut core, io) =
            rt_pair(start, start.speed, 1000.0, Capacities::default()).expect("loop");
        let mut drain = live_drain(io);
        let mut sink = Count::default();
        for k in 0..1000 {
            assert_eq!(core.run_due(core.deadline_ns(k)), 1);
        }
        std::thread::sleep(Duration::from_millis(1050));
        let Ok(()) = drain.drain(&mut sink, &settings());
        assert_eq!(sink.1, [1000.0]);
        // Ticks 1000–1999 processed at one wake-up 100 ms after tick 1999's deadline.
        assert_eq!(core.run_due(core.deadline_ns(1999) + 100_000_000), 1000);
        std::thread::sleep(Duration::from_millis(1000));
        let Ok(()) = drain.drain(&mut sink, &settings());
        assert_eq!(sink.0, 2000);
        assert_eq!(sink.1.len(), 2);
        assert!((sink.1[1] - 1000.0 / 1.1).abs() < 1e-3, "{:?}", sink.1);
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
        let mut drain = live_drain(io);
        let mut sink = Count::default();
        let Ok(()) = drain.drain(&mut sink, &settings());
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
