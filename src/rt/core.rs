//! The loop's work, without a thread or clock: [`RtCore::run_due`] processes every tick whose
//! deadline has passed, so a test can drive it with any time sequence.

mod faults;
mod feedback_loop;
mod steering_loop;

use steering_loop::Steering;

use std::sync::Arc;

use crate::analysis::regulation::SpeedController;
use crate::integrate::Tolerance;
use crate::math::Vec3;
use crate::model::running::RunningParams;
use crate::model::running::spatial::LegPlacement;
use crate::sim::{EventKind, EventSink, SimError, SpatialEvent, SpatialSim};

use super::command::{ResetPoint, Target};
use super::feedback::{
    ApexDetector, FeedbackSettings, MeasuredApex, MeasuredRegulator, MeasuredState,
};
use super::handoff::{SlotReader, SlotWriter, latest_slot, queue};
use super::records::{EventRecord, TickRecord};
use super::stats::RtStats;

/// Most ticks processed in one [`RtCore::run_due`] call; the rest follow in the next call, so
/// no tick is skipped, only delayed.
pub const MAX_CATCH_UP: u32 = 1000;
/// Events one tick can hold (a 1 ms tick has at most a few).
const EVENTS_PER_TICK: usize = 16;
/// The tick's event buffer.
type TickEvents = crate::sim::EventBuffer<EVENTS_PER_TICK, SpatialEvent>;
/// Most simulator events in one tick before it is a fault (as `SpatialSim::advance_to`).
const MAX_EVENTS_PER_TICK: usize = 64;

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
    sim: SpatialSim,
    rate_hz: f64,
    k: u64,
    scheduled: RunningParams,
    commanded_speed: f64,
    controller: Option<SpeedController>,
    steering: Steering,
    reset: ResetPoint,
    fallback: ResetPoint,
    stride_offset: u64,
    buf: TickEvents,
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
    /// δ for the robot's coming stance, from the last measured apex (published at once).
    robot_delta: Option<f64>,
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
    let sim = SpatialSim::at_apex(
        start.params,
        LegPlacement::VBLA,
        0.0,
        Vec3::new(0.0, 0.0, start.height),
        Vec3::new(start.speed, 0.0, 0.0),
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
        steering: Steering::default(),
        reset: start,
        fallback: start,
        stride_offset: 0,
        buf: TickEvents::default(),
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
            self.command_steering(target.steering);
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
        sample.stride += self.stride_offset;
        let compute_ns = started.elapsed().as_nanos().min(u128::from(u64::MAX)) as u64;
        let record = TickRecord {
            k: self.k,
            sample,
            commanded_speed: self.commanded_speed,
            steering: self.steering_state(&sample),
            params: *self.sim.params(),
            robot_amplitude: self.robot_amplitude(),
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

    /// `SpatialSim::advance_to` event by event, so that at each apex (the state is there, in
    /// flight, the leg force zero) the speed controller, if any, sets δ for the coming stride
    /// and the heading controller its steering offset, before the simulator goes on: the result
    /// is the same whatever the tick grid.
    fn advance_sim(&mut self, t: f64) -> Result<(), SimError> {
        for _ in 0..MAX_EVENTS_PER_TICK {
            if self.sim.t() >= t {
                return Ok(());
            }
            if let Some(e) = self.sim.next_event(t)? {
                self.buf.push(e);
                match e.kind {
                    EventKind::Fall => return Ok(()),
                    EventKind::Apex => {
                        // The offset first: the turn it makes changes the δ that keeps the speed.
                        self.steer(&e);
                        self.regulate(&e)?;
                    }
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
    fn regulate(&mut self, apex: &SpatialEvent) -> Result<(), SimError> {
        let Some(ctl) = &self.controller else {
            return Ok(());
        };
        let delta = if self.feedback.live {
            match self.feedback.delta.take() {
                Some(d) => d,
                None => return Ok(()),
            }
        } else {
            // About the turning gait, not the straight one the controller was linearized on.
            let (d_delta, d_height) = self.turn_offsets();
            let height = apex.x[2] - self.sim.floor() - d_height;
            ctl.amplitude(apex.x[3].hypot(apex.x[4]), height) + d_delta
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

    /// An event of the simulator in the loop's numbering (strides continue across restarts;
    /// the simulator restarts where the template was, so positions need nothing).
    fn shifted(&self, mut e: SpatialEvent) -> SpatialEvent {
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
