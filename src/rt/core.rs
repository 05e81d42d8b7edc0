//! The loop's work, without a thread or clock: [`RtCore::run_due`] processes every tick whose
//! deadline has passed, so a test can drive it with any time sequence.

mod feedback_loop;

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::analysis::regulation::SpeedController;
use crate::integrate::Tolerance;
use crate::model::running::RunningParams;
use crate::sim::{Event, EventBuffer, EventKind, EventSink, RunningSim, Sample, SimError};

use super::command::{ResetPoint, Target};
use super::feedback::{
    ApexDetector, FeedbackSettings, MeasuredApex, MeasuredRegulator, MeasuredState,
};
use super::handoff::{SlotReader, SlotWriter, latest_slot, queue};
use crate::math::Vec2;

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
    /// Commanded forward speed (m/s).
    pub commanded_speed: f64,
    /// The model parameters of the stride in progress (δ as regulated for it).
    pub params: RunningParams,
    /// How late the wake-up that processed this tick was, after t_k (ns).
    pub lateness_ns: i64,
    /// Compute and hand-off time of this tick (ns).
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
    /// Set when the template restarted from the robot's measured apex (`event` is that apex,
    /// of kind `Apex`): measured minus template state at the resync.
    pub resync: Option<ResyncCorrection>,
}

/// Measured minus template centre of mass at a resync, in the sagittal plane (x, height).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResyncCorrection {
    /// Position correction (m).
    pub position: Vec2,
    /// Velocity correction (m/s).
    pub velocity: Vec2,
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
    /// Measured states taken by the loop.
    pub measured_samples: AtomicU64,
    /// Measured states refused by the loop (not later than the one before).
    pub measured_out_of_order: AtomicU64,
    /// Apexes found in the measured states.
    pub measured_apexes: AtomicU64,
    /// Speed of the last measured apex (m/s), as `f64::to_bits` (NaN before the first).
    pub measured_apex_speed: AtomicU64,
    /// Times the feedback went stale (no measured state for `STALE_AFTER`).
    pub feedback_stale: AtomicU64,
    /// 1 while the feedback is live (a mode is set and measured states are fresh), else 0.
    pub feedback_live: AtomicU64,
    /// Resyncs made.
    pub resyncs: AtomicU64,
    /// Size of the last resync's position correction (m), as `f64::to_bits`.
    pub resync_correction: AtomicU64,
}

impl RtStats {
    fn new() -> Self {
        let s = Self::default();
        Self::set_f64(&s.measured_apex_speed, f64::NAN);
        s
    }
    fn add(counter: &AtomicU64, n: u64) {
        counter.fetch_add(n, Ordering::Relaxed);
    }
    fn set_f64(slot: &AtomicU64, v: f64) {
        slot.store(v.to_bits(), Ordering::Relaxed);
    }
    /// Reads a counter.
    pub fn get(counter: &AtomicU64) -> u64 {
        counter.load(Ordering::Relaxed)
    }
    /// Reads a value stored as `f64::to_bits`.
    pub fn get_f64(slot: &AtomicU64) -> f64 {
        f64::from_bits(slot.load(Ordering::Relaxed))
    }
}

/// Sizes of the hand-off queues.
#[derive(Clone, Copy, Debug)]
pub struct Capacities {
    /// Samples (at 1 kHz, 4096 is 4 s of slack for the publishing side).
    pub samples: usize,
    /// Events.
    pub events: usize,
    /// Measured states (at 1 kHz, 256 is a quarter second).
    pub measured: usize,
}

impl Default for Capacities {
    fn default() -> Self {
        Self {
            samples: 4096,
            events: 1024,
            measured: 256,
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
    /// The robot's measured states, in time order (checked first: `telemetry::measured`).
    pub measured: rtrb::Producer<MeasuredState>,
    /// Counters.
    pub stats: Arc<RtStats>,
}

/// The loop state: the simulator, the tick counter and the RT ends of the hand-offs. Built by
/// [`rt_pair`] (with an example of driving it), advanced by [`RtCore::run_due`].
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
    measured: rtrb::Consumer<MeasuredState>,
    feedback: FeedbackState,
    stats: Arc<RtStats>,
}

/// The loop's side of the feedback (see [`super::feedback`]).
#[derive(Clone, Copy, Debug, Default)]
struct FeedbackState {
    settings: FeedbackSettings,
    detector: ApexDetector,
    regulator: MeasuredRegulator,
    /// Loop time of the last measured state taken.
    last_sample: Option<f64>,
    /// Whether the feedback is live (a mode is set and the measured states are fresh).
    live: bool,
    /// δ for the next template stride, from the last measured apex.
    delta: Option<f64>,
    /// A resync to make at the template's next flight tick, and its deadline.
    resync: Option<(MeasuredApex, f64)>,
}

/// Builds the loop state at the apex `start` (t = 0) and the I/O side's ends.
///
/// # Example
///
/// The node's loop without its thread: 100 ms of the marathon gait at 1 kHz, each tick due
/// at its deadline k / rate_hz and advanced exactly to it ([`RtCore::run_due`]):
///
/// ```
/// use quartic_gait::model::running::RunningParams;
/// use quartic_gait::rt::{Capacities, ResetPoint, rt_pair};
/// use quartic_gait::sim::{EventKind, Phase};
///
/// let start = ResetPoint::limit_cycle(RunningParams::marathon())?; // its apex
/// let (mut core, mut io) = rt_pair(start, start.speed, 1000.0, Capacities::default())?;
/// for k in 0..=100 {
///     assert_eq!(core.run_due(core.deadline_ns(k)), 1); // one tick per deadline
/// }
/// let mut ticks = Vec::new();
/// while let Ok(tick) = io.samples.pop() {
///     ticks.push(tick);
/// }
/// assert_eq!(ticks.len(), 101);
/// assert_eq!((ticks[100].k, ticks[100].sample.t), (100, 0.1)); // exactly on the grid
/// // The first touchdown, at its located time between two ticks, then stance.
/// let td = io.events.pop().expect("a touchdown");
/// assert_eq!(td.event.kind, EventKind::Touchdown);
/// assert!((td.event.t - 0.085195).abs() < 1e-6);
/// assert_eq!(ticks[100].sample.phase, Phase::Stance);
/// assert!((ticks[100].sample.force.norm() - 441.0).abs() < 1.0); // N
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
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
    let (measured_tx, measured_rx) = queue(caps.measured.max(1));
    let stats = Arc::new(RtStats::new());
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
        measured: measured_rx,
        feedback: FeedbackState::default(),
        stats: stats.clone(),
    };
    let io = RtIo {
        samples: sample_rx,
        events: event_rx,
        targets: target_tx,
        resets: reset_tx,
        measured: measured_tx,
        stats,
    };
    Ok((core, io))
}

impl RtCore {
    /// Tick rate (Hz).
    pub fn rate_hz(&self) -> f64 {
        self.rate_hz
    }

    /// Index of the next tick to process.
    pub fn next_tick(&self) -> u64 {
        self.k
    }

    /// Model time of tick k: t_k = k / rate_hz (s since the origin).
    pub fn tick_time(&self, k: u64) -> f64 {
        k as f64 / self.rate_hz
    }

    /// Deadline of tick k on the clock (ns since the origin).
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
            self.feedback.settings = target.feedback;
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
        self.take_measured(t);
        if let Some(apex) = self.due_resync(t) {
            self.resync(apex);
        }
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
            params: *self.sim.params(),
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

    /// At a template apex: δ for the stride starting here from the controller (a few flops),
    /// for the template's own apex state, or with live feedback from the robot's last measured
    /// apex (the template's apex is not the robot's; without a new measured apex δ stays).
    fn regulate(&mut self, apex: &Event) -> Result<(), SimError> {
        let Some(ctl) = &self.controller else {
            return Ok(());
        };
        let delta = if self.feedback.live {
            match self.feedback.delta.take() {
                Some(d) => d,
                None => return Ok(()),
            }
        } else {
            ctl.amplitude(apex.x[1], apex.x[2] - self.sim.floor())
        };
        self.set_stride_amplitude(delta)
    }

    fn set_stride_amplitude(&mut self, delta: f64) -> Result<(), SimError> {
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
            if matches!(
                e.kind,
                EventKind::Touchdown | EventKind::Liftoff | EventKind::Apex
            ) {
                let record = EventRecord {
                    event: self.shifted(*e),
                    fault: None,
                    resync: None,
                };
                push_event(&mut self.events, &self.stats, record);
            }
        }
    }

    fn emit_fall(&mut self, mut at: Event, fault: Fault) {
        at.kind = EventKind::Fall;
        let record = EventRecord {
            event: self.shifted(at),
            fault: Some(fault),
            resync: None,
        };
        push_event(&mut self.events, &self.stats, record);
    }

    /// An event of the simulator in the loop's coordinates (positions and strides continue
    /// across restarts).
    fn shifted(&self, mut e: Event) -> Event {
        e.x[0] += self.x_offset;
        e.foot.x += self.x_offset;
        e.stride += self.stride_offset;
        e
    }
}

/// Hands an event over; a full queue drops it and counts the drop.
fn push_event(events: &mut rtrb::Producer<EventRecord>, stats: &RtStats, record: EventRecord) {
    if events.push(record).is_err() {
        RtStats::add(&stats.event_drops, 1);
    }
}
