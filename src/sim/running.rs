//! The hybrid simulator of the quartic running model: offline (event to event) and real-time
//! (exactly `dt` per call, however many events fall inside) modes share one code path.
//!
//! Flight is solved in closed form ([`Ballistic`]); stance is integrated by Dormand–Prince 8(5,3)
//! ([`DormandPrince853`]) with the liftoff guard and the mid-stance and peak-force monitors
//! located on its dense output (the monitors can be switched off, [`StanceMonitors`], where only
//! the apexes matter). At the default tolerance it takes about a quarter of the steps of
//! Dormand–Prince 5(4) (26 against 110 accepted steps per marathon stride), and the cost of the
//! guard scan is per step.
//! Nothing here allocates after construction.
//!
//! One concept, the simulator, in one file (over 400 lines): its constructors, its inputs
//! (parameters, floor, pushes), its phase transitions and the loops of the two modes all act on
//! the same private state. What it emits and records is in `events.rs` and `records.rs`, the
//! stance integration in `stance_dispatch.rs`.

use super::driver;
use super::events::EventQueue;
use super::stance_dispatch::{StanceRun, advance_stance};
use super::{ApexState, Event, EventKind, EventSink, Phase, Sample, SimError, StanceRecord};
use crate::integrate::{
    self, Advance, DenseIntegrator, DormandPrince853, IntegrateError, Tolerance,
};
use crate::math::{Vec2, Vector};
use crate::model::ModelError;
use crate::model::running::{
    Ballistic, FallGuard, FlightFailure, LegKinematics, LiftoffGuard, MaxCompressionGuard,
    PeakForceGuard, RunningParams, Stance, touchdown_angle, vbla_direction, vbla_foot_point,
};

/// Integrator steps allowed per call of [`RunningSim::next_event`].
pub(super) const MAX_STEPS_PER_CALL: usize = 100_000;
/// A stance longer than this many natural periods 2π/ω never lifts off (α ≥ A: no flight).
const MAX_STANCE_PERIODS: f64 = 20.0;

/// Which stance events a [`RunningSim`] looks for besides liftoff and falls.
///
/// The monitors never change the trajectory, only what is reported: the apex return map needs
/// touchdown, liftoff and apex alone, and skips the cost of locating the other two.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StanceMonitors {
    /// [`EventKind::MaxCompression`] and [`EventKind::PeakForce`] events, and the
    /// [`StanceRecord`]'s `max_compression`, `t_max_compression` and `peak_force` (the default).
    #[default]
    All,
    /// Neither: those three [`StanceRecord`] fields are NaN.
    None,
}

/// The mutable hybrid state of the running model (Drake's Context); [`RunningParams`] is the
/// immutable model.
#[derive(Clone, Debug)]
pub struct RunningSim {
    params: RunningParams,
    pending: Option<RunningParams>,
    floor: f64,
    t: f64,
    x: Vector<4>,
    phase: Phase,
    arc: Ballistic,
    apex_due: Option<f64>,
    touchdown_due: f64,
    foot: Vec2,
    stride: u64,
    touchdown_position: Vec2,
    stance: StanceRecord,
    last_apex_speed: f64,
    fallen_at: Option<f64>,
    ig: DormandPrince853<4>,
    /// First step of the last stance, the first step of the next one (the step-size proposal
    /// left at liftoff is tuned to the end of stance and is often rejected at touchdown).
    stance_first_step: Option<f64>,
    monitors: StanceMonitors,
    queue: EventQueue,
}

impl RunningSim {
    /// Starts at a touchdown with velocity `v` = (ẋ, ẏ), ẏ < 0: the foot is placed by VBLA on the
    /// floor at height 0, and the position follows (this is how Table I's X(0) is read).
    pub fn at_touchdown(
        params: RunningParams,
        t0: f64,
        velocity: Vec2,
        tol: Tolerance,
    ) -> Result<Self, SimError> {
        let params = params.validated()?;
        if !(velocity.x.is_finite() && velocity.y.is_finite()) {
            return Err(ModelError::InvalidState("touchdown velocity must be finite").into());
        }
        if velocity.y >= 0.0 {
            return Err(ModelError::InvalidState(
                "touchdown requires a descending velocity (ẏ < 0)",
            )
            .into());
        }
        let o = vbla_direction(&params, velocity.x, velocity.y);
        let x = Vector::<4>::new(0.0, velocity.x, -params.leg_length * o.y, velocity.y);
        let mut sim = Self::blank(params, t0, x, tol);
        sim.begin_stance(t0, x);
        Ok(sim)
    }

    /// Starts at an apex with forward speed `speed` and height `height` above the floor.
    pub fn at_apex(
        params: RunningParams,
        t0: f64,
        speed: f64,
        height: f64,
        tol: Tolerance,
    ) -> Result<Self, SimError> {
        let params = params.validated()?;
        if !(speed.is_finite() && height.is_finite()) {
            return Err(ModelError::InvalidState("apex speed and height must be finite").into());
        }
        if speed <= 0.0 {
            return Err(SimError::BackwardRunning { t: t0, speed });
        }
        if height <= 0.0 {
            return Err(ModelError::InvalidState("apex height must be above the floor").into());
        }
        let x = Vector::<4>::new(0.0, speed, height, 0.0);
        let mut sim = Self::blank(params, t0, x, tol);
        sim.touchdown_position = Vec2::new(0.0, height);
        sim.begin_flight(t0, x)?;
        sim.last_apex_speed = speed;
        Ok(sim)
    }

    fn blank(params: RunningParams, t0: f64, x: Vector<4>, tol: Tolerance) -> Self {
        Self {
            params,
            pending: None,
            floor: 0.0,
            t: t0,
            x,
            phase: Phase::Flight,
            arc: Ballistic {
                t0,
                x0: x,
                gravity: params.gravity,
            },
            apex_due: None,
            touchdown_due: f64::INFINITY,
            foot: Vec2::zeros(),
            stride: 0,
            touchdown_position: Vec2::new(x[0], x[2]),
            stance: StanceRecord {
                t_liftoff: f64::NAN,
                ..Default::default()
            },
            last_apex_speed: f64::NAN,
            fallen_at: None,
            stance_first_step: None,
            monitors: StanceMonitors::All,
            ig: DormandPrince853::new(tol),
            queue: EventQueue::default(),
        }
    }

    /// Chooses the stance monitors, for the stance in progress too ([`StanceMonitors::All`] by
    /// default).
    pub fn with_monitors(mut self, monitors: StanceMonitors) -> Self {
        self.monitors = monitors;
        if monitors == StanceMonitors::None {
            self.stance = self.stance.without_monitors();
        }
        self
    }

    /// Parameters in force.
    pub fn params(&self) -> &RunningParams {
        &self.params
    }
    /// Current time (s).
    pub fn t(&self) -> f64 {
        self.t
    }
    /// Current state (x, ẋ, y, ẏ).
    pub fn state(&self) -> &Vector<4> {
        &self.x
    }
    /// Current phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }
    /// Stride index (touchdowns so far).
    pub fn stride(&self) -> u64 {
        self.stride
    }
    /// The current or last stance.
    pub fn stance(&self) -> &StanceRecord {
        &self.stance
    }
    /// Floor height (m).
    pub fn floor(&self) -> f64 {
        self.floor
    }
    /// Centre-of-mass position at the last touchdown.
    pub fn touchdown_position(&self) -> Vec2 {
        self.touchdown_position
    }
    /// Forward speed at the last apex (m/s; NaN before the first).
    pub fn last_apex_speed(&self) -> f64 {
        self.last_apex_speed
    }
    /// Integrator work counters.
    pub fn integrator_stats(&self) -> integrate::Stats {
        self.ig.stats()
    }

    /// New parameters that take effect at the next apex (so the leg force stays continuous).
    pub fn schedule_params(&mut self, params: RunningParams) -> Result<(), ModelError> {
        self.pending = Some(params.validated()?);
        Ok(())
    }

    /// New parameters right now, during flight (the leg force is zero, so nothing jumps): what a
    /// stride-to-stride controller uses at the apex for the stride that starts there. Fails in
    /// stance (use [`schedule_params`](Self::schedule_params)).
    pub fn set_params_in_flight(&mut self, params: RunningParams) -> Result<(), SimError> {
        if self.phase != Phase::Flight {
            return Err(
                ModelError::InvalidState("parameters can change at once only in flight").into(),
            );
        }
        self.params = params.validated()?;
        self.arc.gravity = self.params.gravity;
        self.schedule_touchdown()
    }

    /// Changes the floor height (a step in the ground); takes effect for the next touchdown.
    pub fn set_floor(&mut self, floor: f64) -> Result<(), SimError> {
        if !floor.is_finite() {
            return Err(ModelError::InvalidState("floor height must be finite").into());
        }
        self.floor = floor;
        if self.phase == Phase::Flight {
            self.schedule_touchdown()?;
        }
        Ok(())
    }

    /// Adds an impulsive velocity change Δv (a push) at the current instant.
    pub fn push(&mut self, dv: Vec2) -> Result<(), SimError> {
        self.x[1] += dv.x;
        self.x[3] += dv.y;
        match self.phase {
            Phase::Flight => self.begin_flight(self.t, self.x),
            Phase::Stance => {
                let stance = Stance::new(&self.params, self.foot);
                self.ig.init(&stance, self.t, self.x);
                Ok(())
            }
        }
    }

    fn begin_stance(&mut self, t: f64, x: Vector<4>) {
        let o = vbla_direction(&self.params, x[1], x[3]);
        self.foot = Vec2::new(x[0] + self.params.leg_length * o.x, self.floor);
        self.phase = Phase::Stance;
        self.stride += 1;
        self.touchdown_position = Vec2::new(x[0], x[2]);
        self.stance = StanceRecord {
            t_touchdown: t,
            t_liftoff: f64::NAN,
            touchdown_state: x,
            liftoff_state: x,
            foot: self.foot,
            max_compression: 0.0,
            t_max_compression: t,
            peak_force: 0.0,
            touchdown_angle: touchdown_angle(&self.params, x[1], x[3]),
        };
        if self.monitors == StanceMonitors::None {
            self.stance = self.stance.without_monitors();
        }
        let stance = Stance::new(&self.params, self.foot);
        if let Some(h) = self.stance_first_step {
            self.ig.set_initial_step(h);
        }
        self.ig.init(&stance, t, x);
    }

    fn begin_flight(&mut self, t: f64, x: Vector<4>) -> Result<(), SimError> {
        self.phase = Phase::Flight;
        self.arc = Ballistic {
            t0: t,
            x0: x,
            gravity: self.params.gravity,
        };
        self.apex_due = self.arc.apex_time();
        self.schedule_touchdown()
    }

    fn schedule_touchdown(&mut self) -> Result<(), SimError> {
        self.touchdown_due = match self.arc.touchdown_time(&self.params, self.floor) {
            Ok(t) => t,
            Err(FlightFailure::NoClearance { t, foot_height }) => {
                return Err(SimError::NeverTouchesDown { t, foot_height });
            }
            Err(FlightFailure::NonFinite) => {
                return Err(IntegrateError::NonFinite { t: self.t }.into());
            }
        };
        Ok(())
    }

    fn event(&self, kind: EventKind) -> Event {
        self.event_at(kind, self.t, self.x)
    }

    fn event_at(&self, kind: EventKind, t: f64, x: Vector<4>) -> Event {
        Event {
            kind,
            t,
            x,
            foot: match self.phase {
                Phase::Stance => self.foot,
                Phase::Flight => vbla_foot_point(&self.params, &x),
            },
            stride: self.stride,
            touchdown_angle: self.stance.touchdown_angle,
        }
    }

    /// Contact point in stance, VBLA foot point in flight.
    pub(super) fn foot_point(&self) -> Vec2 {
        match self.phase {
            Phase::Stance => self.foot,
            Phase::Flight => vbla_foot_point(&self.params, &self.x),
        }
    }

    /// Advances to the next event or to `t_limit`, whichever comes first, and returns the event.
    ///
    /// Postcondition: on `Ok(None)` the state is at `t_limit`; on `Ok(Some(e))` it is at `e.t`
    /// (after the reset). A `Fall` event leaves the simulator fallen: reset it to go on.
    pub fn next_event(&mut self, t_limit: f64) -> Result<Option<Event>, SimError> {
        if let Some(e) = self.queue.pop() {
            return Ok(Some(e));
        }
        if let Some(t) = self.fallen_at {
            return Err(SimError::Fallen { t });
        }
        match self.phase {
            Phase::Flight => self.next_flight_event(t_limit),
            Phase::Stance => self.next_stance_event(t_limit),
        }
    }

    fn next_flight_event(&mut self, t_limit: f64) -> Result<Option<Event>, SimError> {
        let apex = self.apex_due.unwrap_or(f64::INFINITY);
        let next = apex.min(self.touchdown_due);
        if next > t_limit {
            self.t = t_limit;
            self.x = self.arc.state_at(t_limit);
            return Ok(None);
        }
        self.t = next;
        self.x = self.arc.state_at(next);
        if apex <= self.touchdown_due {
            self.x[3] = 0.0;
            self.apex_due = None;
            self.last_apex_speed = self.x[1];
            if self.x[1] <= 0.0 {
                return Err(SimError::BackwardRunning {
                    t: next,
                    speed: self.x[1],
                });
            }
            if let Some(p) = self.pending.take() {
                self.params = p;
                self.arc.gravity = p.gravity;
                self.schedule_touchdown()?;
            }
            return Ok(Some(self.event(EventKind::Apex)));
        }
        self.begin_stance(next, self.x);
        Ok(Some(self.event(EventKind::Touchdown)))
    }

    fn next_stance_event(&mut self, t_limit: f64) -> Result<Option<Event>, SimError> {
        let params = self.params;
        let stance = Stance::new(&params, self.foot);
        let max_duration = MAX_STANCE_PERIODS * std::f64::consts::TAU / params.omega();
        let t_cap = t_limit.min(self.stance.t_touchdown + max_duration);
        let liftoff = LiftoffGuard(&stance);
        let fall = FallGuard { floor: self.floor };
        let midstance = MaxCompressionGuard(&stance);
        let peak = PeakForceGuard(&stance);
        let guards: [&dyn crate::model::Guard<4>; 2] = [&liftoff, &fall];
        let all: [&dyn crate::model::Guard<4>; 2] = [&midstance, &peak];
        let monitors = match self.monitors {
            StanceMonitors::All => &all[..],
            StanceMonitors::None => &[],
        };
        let mut found = [None::<integrate::Crossing<4>>; 8];
        let mut n = 0;
        let run = StanceRun {
            stance: &stance,
            guards: &guards,
            monitors,
            t_cap,
        };
        let r = advance_stance(&mut self.ig, &run, &mut |c| {
            if n < found.len() {
                found[n] = Some(c);
                n += 1;
            }
        })?;
        for c in found[..n].iter().flatten() {
            let kind = if c.guard == 0 {
                let s = LegKinematics::new(&params, &self.foot, &c.x).compression;
                if s > self.stance.max_compression {
                    self.stance.max_compression = s;
                    self.stance.t_max_compression = c.t;
                }
                EventKind::MaxCompression
            } else {
                self.stance.peak_force = self.stance.peak_force.max(stance.force(&c.x).norm());
                EventKind::PeakForce
            };
            let e = self.event_at(kind, c.t, c.x);
            self.queue.push(e);
        }
        match r {
            Advance::StepLimit => {
                return Err(IntegrateError::MaxSteps {
                    steps: MAX_STEPS_PER_CALL,
                    t: self.ig.t(),
                }
                .into());
            }
            Advance::Reached => {
                self.t = self.ig.t();
                self.x = *self.ig.x();
                if t_cap < t_limit {
                    return Err(SimError::NoLiftoff {
                        t_touchdown: self.stance.t_touchdown,
                        duration: max_duration,
                    });
                }
            }
            Advance::Event(c) => {
                self.t = c.t;
                self.x = c.x;
                if c.guard == 0 {
                    self.stance_first_step = self.ig.first_step();
                    self.stance.t_liftoff = c.t;
                    self.stance.liftoff_state = c.x;
                    let e = self.event(EventKind::Liftoff);
                    self.queue.push(e);
                    self.begin_flight(c.t, c.x)?;
                } else {
                    self.fallen_at = Some(c.t);
                    let e = self.event(EventKind::Fall);
                    self.queue.push(e);
                }
            }
        }
        Ok(self.queue.pop())
    }

    /// Real-time mode: advances exactly to `t_target`, pushing every event on the way with its
    /// exact time. After a `Fall` event it stops there and returns `Ok` (the state is at the fall).
    pub fn advance_to(
        &mut self,
        t_target: f64,
        events: &mut impl EventSink,
    ) -> Result<(), SimError> {
        driver::advance_to(self, t_target, events)
    }

    /// Offline mode: runs to the next apex, pushing the events on the way.
    pub fn next_apex(&mut self, events: &mut impl EventSink) -> Result<ApexState, SimError> {
        driver::run_to_apex(self, events)?;
        Ok(self.apex_state())
    }

    /// The current state as an apex record (meaningful right after an apex event).
    pub fn apex_state(&self) -> ApexState {
        ApexState {
            t: self.t,
            x: self.x,
            touchdown_position: self.touchdown_position,
            floor: self.floor,
        }
    }

    /// The template's state now.
    pub fn sample(&self) -> Sample {
        Sample::of(self)
    }

    /// Mechanical energy ½m‖v‖² + m·g·y + ½k·s² (J; conserved when ε = 0).
    pub fn energy(&self) -> f64 {
        let p = &self.params;
        let s = self.sample();
        0.5 * p.mass * (self.x[1] * self.x[1] + self.x[3] * self.x[3])
            + p.mass * p.gravity * self.x[2]
            + 0.5 * p.stiffness * s.compression * s.compression
    }
}

impl driver::EventStepper for RunningSim {
    type Event = Event;
    fn now(&self) -> f64 {
        self.t
    }
    fn step_event(&mut self, t_limit: f64) -> Result<Option<Event>, SimError> {
        self.next_event(t_limit)
    }
    fn kind_and_time(e: &Event) -> (EventKind, f64) {
        (e.kind, e.t)
    }
}
