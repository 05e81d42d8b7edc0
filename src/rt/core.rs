//! The loop's work, without a thread or clock: [`RtCore::run_due`] processes every tick whose
//! deadline has passed, so a test can drive it with any time sequence.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::analysis::regulation::SpeedController;
use crate::integrate::Tolerance;
use crate::model::running::RunningParams;
use crate::sim::{Event, EventBuffer, EventKind, EventSink, RunningSim, Sample, SimError};

use super::command::{ResetPoint, Target};
use super::handoff::{SlotReader, SlotWriter, latest_slot, queue};

/// Most ticks processed in one [`RtCore::run_due`] call; the rest follow in the next call, so
/// no tick is skipped, only delayed.
pub const MAX_CATCH_UP: u32 = 1000;
/// Events one tick can hold (a 1 ms tick has at most a few).
const EVENTS_PER_TICK: usize = 16;
/// Most simulator events in one tick before it is a fault (as `RunningSim::advance_to`).
const MAX_EVENTS_PER_TICK: usize = 64;

/// Why the loop reset the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    /// The centre of mass reached the floor (a `Fall` event).
    Fell,
    /// The stance never ended (no flight).
    NoLiftoff,
    /// The flight never touched down.
    NeverTouchesDown,
    /// The forward speed at an apex was not positive.
    BackwardRunning,
    /// Too many events in one tick (grazing contact).
    TooManyEvents,
    /// The integrator failed.
    Integrate,
    /// Invalid parameters or state.
    Model,
}

impl Fault {
    fn of(e: &SimError) -> Self {
        match e {
            SimError::Model(_) => Fault::Model,
            SimError::Integrate(_) => Fault::Integrate,
            SimError::NeverTouchesDown { .. } => Fault::NeverTouchesDown,
            SimError::NoLiftoff { .. } => Fault::NoLiftoff,
            SimError::BackwardRunning { .. } => Fault::BackwardRunning,
            SimError::Fallen { .. } => Fault::Fell,
            SimError::TooManyEvents { .. } => Fault::TooManyEvents,
        }
    }

    /// A short description for logs.
    pub fn describe(self) -> &'static str {
        match self {
            Fault::Fell => "the centre of mass reached the floor",
            Fault::NoLiftoff => "the stance did not end (no flight)",
            Fault::NeverTouchesDown => "the flight cannot touch down",
            Fault::BackwardRunning => "the apex speed was not positive",
            Fault::TooManyEvents => "too many events in one tick",
            Fault::Integrate => "the stance integration failed",
            Fault::Model => "invalid parameters or state",
        }
    }
}

/// One tick's output: the exact model state at t_k = k / rate_hz.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickRecord {
    /// Tick index k.
    pub k: u64,
    /// Model state at t_k (`sample.t` = t_k, seconds since the loop's origin).
    pub sample: Sample,
    /// Commanded forward speed [m/s].
    pub commanded_speed: f64,
    /// How late the wake-up that processed this tick was, after t_k [ns].
    pub lateness_ns: i64,
    /// Compute and hand-off time of this tick [ns].
    pub compute_ns: u64,
    /// Whether an earlier tick was processed by the same wake-up (this one was caught up).
    pub caught_up: bool,
}

/// A gait event (touchdown, liftoff, apex, fall) at its exact time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventRecord {
    /// The event (`event.t` in seconds since the loop's origin; positions continue across
    /// resets).
    pub event: Event,
    /// Set on the `Fall` event that a fault produced; the model was reset after it.
    pub fault: Option<Fault>,
}

/// Counters shared with the I/O side (relaxed atomics; the loop only increments).
#[derive(Debug, Default)]
pub struct RtStats {
    /// Ticks processed.
    pub ticks: AtomicU64,
    /// Ticks processed by a wake-up later than the next tick's deadline (caught up).
    pub overruns: AtomicU64,
    /// Samples dropped because the sample queue was full.
    pub sample_drops: AtomicU64,
    /// Events dropped because the event queue or the per-tick buffer was full.
    pub event_drops: AtomicU64,
    /// Faults (falls and model errors), each followed by a reset.
    pub faults: AtomicU64,
    /// Parameter targets the model refused (should stay 0: the I/O side checks them first),
    /// including a regulated δ outside (α, ℓ0) (the stride then keeps its δ).
    pub refused_targets: AtomicU64,
    /// Apexes at which the speed controller set δ for the coming stride.
    pub regulated_strides: AtomicU64,
}

impl RtStats {
    fn add(counter: &AtomicU64, n: u64) {
        counter.fetch_add(n, Ordering::Relaxed);
    }
    /// Reads a counter.
    pub fn get(counter: &AtomicU64) -> u64 {
        counter.load(Ordering::Relaxed)
    }
}

/// Sizes of the hand-off queues.
#[derive(Clone, Copy, Debug)]
pub struct Capacities {
    /// Samples (at 1 kHz, 4096 is 4 s of slack for the publishing side).
    pub samples: usize,
    /// Events.
    pub events: usize,
}

impl Default for Capacities {
    fn default() -> Self {
        Self {
            samples: 4096,
            events: 1024,
        }
    }
}

/// The I/O side's ends of the hand-offs.
pub struct RtIo {
    /// Tick records, in tick order.
    pub samples: rtrb::Consumer<TickRecord>,
    /// Events, in time order.
    pub events: rtrb::Consumer<EventRecord>,
    /// Parameters and commanded speed (applied at the next apex).
    pub targets: SlotWriter<Target>,
    /// Where to restart after a fault.
    pub resets: SlotWriter<ResetPoint>,
    /// Counters.
    pub stats: Arc<RtStats>,
}

/// The loop state: the simulator, the tick counter and the RT ends of the hand-offs.
pub struct RtCore {
    sim: RunningSim,
    rate_hz: f64,
    k: u64,
    scheduled: RunningParams,
    commanded_speed: f64,
    controller: Option<SpeedController>,
    reset: ResetPoint,
    fallback: ResetPoint,
    x_offset: f64,
    stride_offset: u64,
    buf: EventBuffer<EVENTS_PER_TICK>,
    buf_dropped: u64,
    samples: rtrb::Producer<TickRecord>,
    events: rtrb::Producer<EventRecord>,
    targets: SlotReader<Target>,
    resets: SlotReader<ResetPoint>,
    stats: Arc<RtStats>,
}

/// Builds the loop state at the apex `start` (t = 0) and the I/O side's ends.
pub fn rt_pair(
    start: ResetPoint,
    commanded_speed: f64,
    rate_hz: f64,
    caps: Capacities,
) -> Result<(RtCore, RtIo), SimError> {
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(crate::model::ModelError::InvalidParameter {
            name: "rate_hz",
            value: rate_hz,
            requirement: "must be > 0 Hz",
        }
        .into());
    }
    let sim = RunningSim::at_apex(
        start.params,
        0.0,
        start.speed,
        start.height,
        Tolerance::DEFAULT,
    )?;
    let (sample_tx, sample_rx) = queue(caps.samples.max(1));
    let (event_tx, event_rx) = queue(caps.events.max(1));
    let (target_tx, target_rx) = latest_slot();
    let (reset_tx, reset_rx) = latest_slot();
    let stats = Arc::new(RtStats::default());
    let core = RtCore {
        sim,
        rate_hz,
        k: 0,
        scheduled: start.params,
        commanded_speed,
        controller: None,
        reset: start,
        fallback: start,
        x_offset: 0.0,
        stride_offset: 0,
        buf: EventBuffer::default(),
        buf_dropped: 0,
        samples: sample_tx,
        events: event_tx,
        targets: target_rx,
        resets: reset_rx,
        stats: stats.clone(),
    };
    let io = RtIo {
        samples: sample_rx,
        events: event_rx,
        targets: target_tx,
        resets: reset_tx,
        stats,
    };
    Ok((core, io))
}

impl RtCore {
    /// Tick rate [Hz].
    pub fn rate_hz(&self) -> f64 {
        self.rate_hz
    }

    /// Index of the next tick to process.
    pub fn next_tick(&self) -> u64 {
        self.k
    }

    /// Model time of tick k: t_k = k / rate_hz [s since the origin].
    pub fn tick_time(&self, k: u64) -> f64 {
        k as f64 / self.rate_hz
    }

    /// Deadline of tick k on the clock [ns since the origin].
    pub fn deadline_ns(&self, k: u64) -> i64 {
        (self.tick_time(k) * 1e9).round() as i64
    }

    /// Shared counters.
    pub fn stats(&self) -> &Arc<RtStats> {
        &self.stats
    }

    /// Processes every tick whose deadline is at or before `now_ns` (at most [`MAX_CATCH_UP`]),
    /// each advanced exactly to its own t_k; returns how many. Ticks after the first in one
    /// call are counted as overruns. No allocation, no lock.
    pub fn run_due(&mut self, now_ns: i64) -> u32 {
        let mut n = 0;
        while n < MAX_CATCH_UP {
            let deadline = self.deadline_ns(self.k);
            if deadline > now_ns {
                break;
            }
            self.tick(now_ns - deadline, n > 0);
            n += 1;
        }
        if n > 1 {
            RtStats::add(&self.stats.overruns, u64::from(n - 1));
        }
        n
    }

    /// Processes tick k: reads the latest commands, advances the model exactly to t_k, hands
    /// the sample and the events over.
    fn tick(&mut self, lateness_ns: i64, caught_up: bool) {
        let started = std::time::Instant::now();
        if let Some(target) = self.targets.latest() {
            self.commanded_speed = target.commanded_speed;
            // Regulation turned off: the fixed δ replaces the controller's at the next apex even
            // if the parameters equal the scheduled (feed-forward) ones.
            let unregulated = self.controller.is_some() && target.controller.is_none();
            self.controller = target.controller;
            if target.params != self.scheduled || unregulated {
                // Applied by the simulator at the next apex, so the leg force stays continuous.
                match self.sim.schedule_params(target.params) {
                    Ok(()) => self.scheduled = target.params,
                    Err(_) => RtStats::add(&self.stats.refused_targets, 1),
                }
            }
        }
        if let Some(r) = self.resets.latest() {
            self.reset = r;
        }
        let t = self.tick_time(self.k);
        self.advance(t);
        let mut sample = self.sim.sample();
        sample.x[0] += self.x_offset;
        sample.foot.x += self.x_offset;
        sample.stride += self.stride_offset;
        let compute_ns = started.elapsed().as_nanos().min(u128::from(u64::MAX)) as u64;
        let record = TickRecord {
            k: self.k,
            sample,
            commanded_speed: self.commanded_speed,
            lateness_ns,
            compute_ns,
            caught_up,
        };
        if self.samples.push(record).is_err() {
            RtStats::add(&self.stats.sample_drops, 1);
        }
        RtStats::add(&self.stats.ticks, 1);
        self.k += 1;
    }

    /// Advances the model to `t`, resetting it to the limit cycle after a fall or a model
    /// error (at most twice per tick: first to the latest reset point, then to the start one).
    fn advance(&mut self, t: f64) {
        for attempt in 0..3 {
            self.buf.clear();
            let result = self.advance_sim(t);
            let mut fault = result.as_ref().err().map(Fault::of);
            let mut fall_at = None;
            for e in self.buf.iter() {
                if e.kind == EventKind::Fall {
                    fault = Some(Fault::Fell);
                    fall_at = Some(*e);
                }
            }
            self.forward_events();
            let Some(fault) = fault else {
                return;
            };
            // The state at the fault: the Fall event, or where the simulator stopped.
            let at = match fall_at {
                Some(e) => e,
                None => {
                    let s = self.sim.sample();
                    Event {
                        kind: EventKind::Fall,
                        t: s.t,
                        x: s.x,
                        foot: s.foot,
                        stride: s.stride,
                        touchdown_angle: 0.0,
                    }
                }
            };
            self.emit_fall(at, fault);
            RtStats::add(&self.stats.faults, 1);
            let point = if attempt == 0 {
                self.reset
            } else {
                self.fallback
            };
            let t0 = if at.t.is_finite() { at.t.min(t) } else { t };
            match RunningSim::at_apex(
                point.params,
                t0,
                point.speed,
                point.height,
                Tolerance::DEFAULT,
            ) {
                Ok(sim) => {
                    self.x_offset += if at.x[0].is_finite() { at.x[0] } else { 0.0 };
                    self.stride_offset += self.sim.stride() + 1;
                    self.sim = sim;
                    self.scheduled = point.params;
                }
                Err(_) => continue,
            }
        }
    }

    /// `RunningSim::advance_to` event by event, so that at each apex (the state is there, in
    /// flight, the leg force zero) the speed controller, if any, sets δ for the coming stride
    /// before the simulator goes on: the result is the same whatever the tick grid.
    fn advance_sim(&mut self, t: f64) -> Result<(), SimError> {
        for _ in 0..MAX_EVENTS_PER_TICK {
            if self.sim.t() >= t {
                return Ok(());
            }
            if let Some(e) = self.sim.next_event(t)? {
                self.buf.push(e);
                match e.kind {
                    EventKind::Fall => return Ok(()),
                    EventKind::Apex => self.regulate(&e)?,
                    _ => {}
                }
            }
        }
        if self.sim.t() >= t {
            Ok(())
        } else {
            Err(SimError::TooManyEvents { t })
        }
    }

    /// At an apex: δ for the stride starting here from the controller (a few flops).
    fn regulate(&mut self, apex: &Event) -> Result<(), SimError> {
        let Some(ctl) = &self.controller else {
            return Ok(());
        };
        let delta = ctl.amplitude(apex.x[1], apex.x[2] - self.sim.floor());
        match self.sim.params().with_amplitude(delta) {
            Ok(p) => {
                self.sim.set_params_in_flight(p)?;
                RtStats::add(&self.stats.regulated_strides, 1);
            }
            // δ outside (α, ℓ0): the stride keeps its δ.
            Err(_) => RtStats::add(&self.stats.refused_targets, 1),
        }
        Ok(())
    }

    /// Hands over this tick's touchdown, liftoff and apex events (the fall is sent by
    /// [`Self::emit_fall`]).
    fn forward_events(&mut self) {
        let dropped = self.buf.dropped();
        if dropped > self.buf_dropped {
            RtStats::add(&self.stats.event_drops, dropped - self.buf_dropped);
            self.buf_dropped = dropped;
        }
        for e in self.buf.iter() {
            match e.kind {
                EventKind::Touchdown | EventKind::Liftoff | EventKind::Apex => {}
                _ => continue,
            }
            let mut e = *e;
            e.x[0] += self.x_offset;
            e.foot.x += self.x_offset;
            e.stride += self.stride_offset;
            if self
                .events
                .push(EventRecord {
                    event: e,
                    fault: None,
                })
                .is_err()
            {
                RtStats::add(&self.stats.event_drops, 1);
            }
        }
    }

    fn emit_fall(&mut self, mut at: Event, fault: Fault) {
        at.kind = EventKind::Fall;
        at.x[0] += self.x_offset;
        at.foot.x += self.x_offset;
        at.stride += self.stride_offset;
        if self
            .events
            .push(EventRecord {
                event: at,
                fault: Some(fault),
            })
            .is_err()
        {
            RtStats::add(&self.stats.event_drops, 1);
        }
    }
}
