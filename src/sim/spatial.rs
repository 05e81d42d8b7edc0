//! The hybrid simulator of the quartic running model in three dimensions, steered by its leg
//! placement: offline (event to event) and real-time (exactly `dt` per call) modes share one
//! code path, as in the planar [`RunningSim`](super::RunningSim).
//!
//! Flight is solved in closed form ([`Ballistic3`]) and its touchdown by Brent's method on the
//! placement's foot height; stance is integrated by Dormand–Prince 8(5,3) with the liftoff and
//! fall guards and the mid-stance and peak-force monitors located on its dense output. The leg
//! placement ([`LegPlacement`], the steering offset φ) is an input that takes effect at the
//! coming touchdown. Nothing here allocates after construction.
//!
//! One file for one simulator: its state (phase, foot, placement, pending parameters, the event
//! queue) is shared by every phase transition, and the invariants between them (a placement
//! takes effect only while the foot is up, parameters change only in flight) are kept here, in
//! one place; the stepping shared with the planar simulator is in [`driver`], the records in
//! `spatial_records`.

use super::driver;
use super::events::EventQueue;
use super::spatial_records::wrap_angle;
use super::{
    EventKind, EventSink, Phase, SimError, SpatialApex, SpatialEvent, SpatialSample,
    SpatialStanceRecord, StanceMonitors,
};
use crate::integrate::{
    self, Advance, DenseIntegrator, DormandPrince853, IntegrateError, Tolerance,
};
use crate::math::{Vec3, Vector};
use crate::model::ModelError;
use crate::model::running::spatial::{
    Ballistic3, LegPlacement, SpatialFallGuard, SpatialLiftoffGuard, SpatialMaxCompressionGuard,
    SpatialPeakForceGuard, SpatialStance, angle_of_attack, foot_point, heading, position, velocity,
};
use crate::model::running::{FlightFailure, RunningParams};

/// Integrator steps allowed per stance call.
const MAX_STEPS_PER_CALL: usize = 100_000;
/// A stance longer than this many natural periods 2π/ω never lifts off.
const MAX_STANCE_PERIODS: f64 = 20.0;

/// The mutable hybrid state of the spatial running model.
#[derive(Clone, Debug)]
pub struct SpatialSim {
    params: RunningParams,
    pending: Option<RunningParams>,
    placement: LegPlacement,
    floor: f64,
    t: f64,
    x: Vector<6>,
    phase: Phase,
    arc: Ballistic3,
    apex_due: Option<f64>,
    touchdown_due: f64,
    foot: Vec3,
    stride: u64,
    stance: SpatialStanceRecord,
    /// The unwrapped heading at the last event: headings are reported continuous over turns.
    heading_at_event: f64,
    last_apex_speed: f64,
    fallen_at: Option<f64>,
    ig: DormandPrince853<6>,
    stance_first_step: Option<f64>,
    monitors: StanceMonitors,
    queue: EventQueue<SpatialEvent>,
}

impl SpatialSim {
    /// Starts at an apex: centre of mass at `position` (z: the height above the floor at 0),
    /// velocity `velocity` with ż = 0, the leg placed by `placement`.
    pub fn at_apex(
        params: RunningParams,
        placement: LegPlacement,
        t0: f64,
        position: Vec3,
        velocity: Vec3,
        tol: Tolerance,
    ) -> Result<Self, SimError> {
        let params = params.validated()?;
        if !(position
            .iter()
            .chain(velocity.iter())
            .all(|v| v.is_finite())
            && t0.is_finite())
        {
            return Err(
                ModelError::InvalidState("apex position and velocity must be finite").into(),
            );
        }
        if !placement.is_finite() {
            return Err(ModelError::InvalidState("leg placement must be finite").into());
        }
        if velocity.z != 0.0 {
            return Err(
                ModelError::InvalidState("an apex has no vertical velocity (ż = 0)").into(),
            );
        }
        if position.z <= 0.0 {
            return Err(ModelError::InvalidState("apex height must be above the floor").into());
        }
        let x = crate::model::running::spatial::state(&position, &velocity);
        let mut sim = Self {
            params,
            pending: None,
            placement,
            floor: 0.0,
            t: t0,
            x,
            phase: Phase::Flight,
            arc: Ballistic3 {
                t0,
                x0: x,
                gravity: params.gravity,
            },
            apex_due: None,
            touchdown_due: f64::INFINITY,
            foot: Vec3::zeros(),
            stride: 0,
            // Before the first stance, the touchdown height is the start's (as the planar sim).
            stance: SpatialStanceRecord {
                t_liftoff: f64::NAN,
                touchdown_state: x,
                liftoff_state: x,
                ..Default::default()
            },
            heading_at_event: heading(&velocity),
            last_apex_speed: velocity.x.hypot(velocity.y),
            fallen_at: None,
            ig: DormandPrince853::new(tol),
            stance_first_step: None,
            monitors: StanceMonitors::All,
            queue: EventQueue::default(),
        };
        sim.begin_flight(t0, x)?;
        Ok(sim)
    }

    /// Chooses the stance monitors ([`StanceMonitors::All`] by default).
    pub fn with_monitors(mut self, monitors: StanceMonitors) -> Self {
        self.monitors = monitors;
        self
    }

    /// Parameters in force.
    pub fn params(&self) -> &RunningParams {
        &self.params
    }
    /// Leg placement in force.
    pub fn placement(&self) -> &LegPlacement {
        &self.placement
    }
    /// Current time (s).
    pub fn t(&self) -> f64 {
        self.t
    }
    /// Current state (x, y, z, ẋ, ẏ, ż).
    pub fn state(&self) -> &Vector<6> {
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
    pub fn stance(&self) -> &SpatialStanceRecord {
        &self.stance
    }
    /// Floor height (m).
    pub fn floor(&self) -> f64 {
        self.floor
    }
    /// Horizontal speed at the last apex (m/s).
    pub fn last_apex_speed(&self) -> f64 {
        self.last_apex_speed
    }
    /// Integrator work counters.
    pub fn integrator_stats(&self) -> integrate::Stats {
        self.ig.stats()
    }

    /// Heading ψ of the velocity now, unwrapped (continuous from the start, rad).
    pub fn heading(&self) -> f64 {
        unwrap_near(self.heading_at_event, heading(&velocity(&self.x)))
    }

    /// Contact point in stance, the placement's foot point in flight.
    pub fn foot_point(&self) -> Vec3 {
        match self.phase {
            Phase::Stance => self.foot,
            Phase::Flight => foot_point(&self.params, &self.placement, &self.x),
        }
    }

    /// A new leg placement: in flight it moves the coming touchdown; in stance it takes effect
    /// from the next flight on (the foot is already down).
    pub fn set_placement(&mut self, placement: LegPlacement) -> Result<(), SimError> {
        if !placement.is_finite() {
            return Err(ModelError::InvalidState("leg placement must be finite").into());
        }
        let before = (self.placement, self.touchdown_due);
        self.placement = placement;
        if self.phase == Phase::Flight {
            let late = match self.schedule_touchdown() {
                Ok(()) => self.touchdown_due < self.t,
                Err(_) => true,
            };
            if late {
                (self.placement, self.touchdown_due) = before;
                return Err(ModelError::InvalidState(
                    "the new leg placement's foot point is already at the floor: change it before the descent takes it there",
                )
                .into());
            }
        }
        Ok(())
    }

    /// New parameters that take effect at the next apex (so the leg force stays continuous).
    pub fn schedule_params(&mut self, params: RunningParams) -> Result<(), ModelError> {
        self.pending = Some(params.validated()?);
        Ok(())
    }

    /// New parameters right now, in flight (the leg force is zero, so nothing jumps).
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

    /// Changes the floor height; takes effect for the next touchdown.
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
    pub fn push(&mut self, dv: Vec3) -> Result<(), SimError> {
        if !dv.iter().all(|v| v.is_finite()) {
            return Err(ModelError::InvalidState("a push must be finite").into());
        }
        self.heading_at_event = self.heading();
        self.x[3] += dv.x;
        self.x[4] += dv.y;
        self.x[5] += dv.z;
        match self.phase {
            Phase::Flight => self.begin_flight(self.t, self.x),
            Phase::Stance => {
                let stance = SpatialStance::new(&self.params, self.foot);
                self.ig.init(&stance, self.t, self.x);
                Ok(())
            }
        }
    }

    fn begin_stance(&mut self, t: f64, x: Vector<6>) {
        let d = self.placement.direction(&self.params, &velocity(&x));
        let p = position(&x) + d * self.params.leg_length;
        // The foot is on the floor: its height is the touchdown guard's root, to rounding.
        self.foot = Vec3::new(p.x, p.y, self.floor);
        self.phase = Phase::Stance;
        self.stride += 1;
        let monitored = if self.monitors == StanceMonitors::All {
            0.0
        } else {
            f64::NAN
        };
        self.stance = SpatialStanceRecord {
            t_touchdown: t,
            t_liftoff: f64::NAN,
            touchdown_state: x,
            liftoff_state: x,
            foot: self.foot,
            max_compression: monitored,
            peak_force: monitored,
            touchdown_angle: angle_of_attack(&d),
            steering: self.placement.steering(),
        };
        let stance = SpatialStance::new(&self.params, self.foot);
        if let Some(h) = self.stance_first_step {
            self.ig.set_initial_step(h);
        }
        self.ig.init(&stance, t, x);
    }

    fn begin_flight(&mut self, t: f64, x: Vector<6>) -> Result<(), SimError> {
        self.phase = Phase::Flight;
        self.arc = Ballistic3 {
            t0: t,
            x0: x,
            gravity: self.params.gravity,
        };
        self.apex_due = self.arc.apex_time();
        self.schedule_touchdown()
    }

    fn schedule_touchdown(&mut self) -> Result<(), SimError> {
        self.touchdown_due =
            match self
                .arc
                .touchdown_time(&self.params, &self.placement, self.floor)
            {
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

    fn event_at(&self, kind: EventKind, t: f64, x: Vector<6>) -> SpatialEvent {
        SpatialEvent {
            kind,
            t,
            x,
            foot: match self.phase {
                Phase::Stance => self.foot,
                Phase::Flight => foot_point(&self.params, &self.placement, &x),
            },
            stride: self.stride,
            steering: self.placement.steering(),
            touchdown_angle: self.stance.touchdown_angle,
        }
    }

    /// Advances to the next event or to `t_limit`, whichever comes first, and returns the event.
    ///
    /// Postcondition: on `Ok(None)` the state is at `t_limit`; on `Ok(Some(e))` it is at `e.t`
    /// (after the reset). A `Fall` event leaves the simulator fallen.
    pub fn next_event(&mut self, t_limit: f64) -> Result<Option<SpatialEvent>, SimError> {
        if let Some(e) = self.queue.pop() {
            return Ok(Some(e));
        }
        if let Some(t) = self.fallen_at {
            return Err(SimError::Fallen { t });
        }
        let e = match self.phase {
            Phase::Flight => self.next_flight_event(t_limit),
            Phase::Stance => self.next_stance_event(t_limit),
        }?;
        if let Some(e) = &e {
            self.heading_at_event = unwrap_near(self.heading_at_event, heading(&velocity(&e.x)));
        }
        Ok(e)
    }

    fn next_flight_event(&mut self, t_limit: f64) -> Result<Option<SpatialEvent>, SimError> {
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
            self.x[5] = 0.0;
            self.apex_due = None;
            self.last_apex_speed = self.x[3].hypot(self.x[4]);
            if let Some(p) = self.pending.take() {
                self.params = p;
                self.arc.gravity = p.gravity;
                self.schedule_touchdown()?;
            }
            return Ok(Some(self.event_at(EventKind::Apex, next, self.x)));
        }
        self.begin_stance(next, self.x);
        Ok(Some(self.event_at(EventKind::Touchdown, next, self.x)))
    }

    fn next_stance_event(&mut self, t_limit: f64) -> Result<Option<SpatialEvent>, SimError> {
        let params = self.params;
        let stance = SpatialStance::new(&params, self.foot);
        let max_duration = MAX_STANCE_PERIODS * std::f64::consts::TAU / params.omega();
        let t_cap = t_limit.min(self.stance.t_touchdown + max_duration);
        let liftoff = SpatialLiftoffGuard(&stance);
        let fall = SpatialFallGuard { floor: self.floor };
        let midstance = SpatialMaxCompressionGuard(&stance);
        let peak = SpatialPeakForceGuard(&stance);
        let guards: [&dyn crate::model::Guard<6>; 2] = [&liftoff, &fall];
        let all: [&dyn crate::model::Guard<6>; 2] = [&midstance, &peak];
        let monitors = match self.monitors {
            StanceMonitors::All => &all[..],
            StanceMonitors::None => &[],
        };
        let mut found = [None::<integrate::Crossing<6>>; 8];
        let mut n = 0;
        let r = integrate::advance_monitored(
            &mut self.ig,
            &stance,
            &guards,
            monitors,
            &mut |c| {
                if n < found.len() {
                    found[n] = Some(c);
                    n += 1;
                }
            },
            t_cap,
            MAX_STEPS_PER_CALL,
        )?;
        for c in found[..n].iter().flatten() {
            let kind = if c.guard == 0 {
                let s = stance.leg(&c.x).compression;
                self.stance.max_compression = self.stance.max_compression.max(s);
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
                    let e = self.event_at(EventKind::Liftoff, c.t, c.x);
                    self.queue.push(e);
                    self.begin_flight(c.t, c.x)?;
                } else {
                    self.fallen_at = Some(c.t);
                    let e = self.event_at(EventKind::Fall, c.t, c.x);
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
        events: &mut impl EventSink<SpatialEvent>,
    ) -> Result<(), SimError> {
        driver::advance_to(self, t_target, events)
    }

    /// Offline mode: runs to the next apex, pushing the events on the way.
    pub fn next_apex(
        &mut self,
        events: &mut impl EventSink<SpatialEvent>,
    ) -> Result<SpatialApex, SimError> {
        driver::run_to_apex(self, events)?;
        Ok(self.apex_state())
    }

    /// The current state as an apex record (meaningful right after an apex event).
    pub fn apex_state(&self) -> SpatialApex {
        SpatialApex {
            t: self.t,
            x: self.x,
            stride: self.stride,
            floor: self.floor,
        }
    }

    /// The template's state now.
    pub fn sample(&self) -> SpatialSample {
        SpatialSample::of(self)
    }

    /// Mechanical energy ½m‖v‖² + m·g·z + ½k·s² (J; conserved when ε = 0).
    pub fn energy(&self) -> f64 {
        let p = &self.params;
        let s = self.sample().compression;
        0.5 * p.mass * velocity(&self.x).norm_squared()
            + p.mass * p.gravity * self.x[2]
            + 0.5 * p.stiffness * s * s
    }
}

/// The angle equal to `a` modulo 2π that is nearest to `reference`.
fn unwrap_near(reference: f64, a: f64) -> f64 {
    reference + wrap_angle(a - reference)
}

impl driver::EventStepper for SpatialSim {
    type Event = SpatialEvent;
    fn now(&self) -> f64 {
        self.t
    }
    fn step_event(&mut self, t_limit: f64) -> Result<Option<SpatialEvent>, SimError> {
        self.next_event(t_limit)
    }
    fn kind_and_time(e: &SpatialEvent) -> (EventKind, f64) {
        (e.kind, e.t)
    }
}
