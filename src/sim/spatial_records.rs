//! What the spatial simulator reports: its located [`SpatialEvent`]s, the [`SpatialStanceRecord`]
//! of each stance, the [`SpatialApex`] (a point of the apex section ż = 0) and the
//! [`SpatialSample`] of the template at one instant (what a 3-D node publishes every tick).

use super::{EventKind, Phase, SpatialSim};
use crate::math::{Vec3, Vector};
use crate::model::running::leg_damping;
use crate::model::running::spatial::{SpatialLeg, SpatialStance, heading, velocity};

/// A located event of the spatial model: exact time, state x⁻, foot point and stride index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialEvent {
    /// What happened.
    pub kind: EventKind,
    /// Exact event time (s).
    pub t: f64,
    /// State (x, y, z, ẋ, ẏ, ż) at the event.
    pub x: Vector<6>,
    /// Contact point in stance, the placement's foot point in flight.
    pub foot: Vec3,
    /// Stride index: incremented at each touchdown.
    pub stride: u64,
    /// Steering offset φ of the leg placement in force (rad).
    pub steering: f64,
    /// Leg angle below the horizontal at this stride's touchdown (rad).
    pub touchdown_angle: f64,
}

/// What one stance looked like.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SpatialStanceRecord {
    /// Touchdown time (s).
    pub t_touchdown: f64,
    /// Liftoff time (s; NaN while the stance lasts).
    pub t_liftoff: f64,
    /// State at touchdown.
    pub touchdown_state: Vector<6>,
    /// State at liftoff.
    pub liftoff_state: Vector<6>,
    /// Contact point (on the floor).
    pub foot: Vec3,
    /// Largest compression (m; NaN without monitors).
    pub max_compression: f64,
    /// Largest leg-force magnitude (N; NaN without monitors).
    pub peak_force: f64,
    /// Leg angle below the horizontal at touchdown (rad).
    pub touchdown_angle: f64,
    /// Steering offset φ this stance was placed with (rad).
    pub steering: f64,
}

impl SpatialStanceRecord {
    /// Contact time t_c (s).
    pub fn contact_time(&self) -> f64 {
        self.t_liftoff - self.t_touchdown
    }

    /// The heading change over the stance, from touchdown to liftoff (rad, in (−π, π]).
    pub fn heading_change(&self) -> f64 {
        let a = heading(&velocity(&self.touchdown_state));
        let b = heading(&velocity(&self.liftoff_state));
        wrap_angle(b - a)
    }
}

/// An angle wrapped into (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let w = a.rem_euclid(std::f64::consts::TAU);
    if w > std::f64::consts::PI {
        w - std::f64::consts::TAU
    } else {
        w
    }
}

/// An apex of the spatial model (ż = 0 in flight).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialApex {
    /// Apex time (s).
    pub t: f64,
    /// World state (x, y, z, ẋ, ẏ, 0).
    pub x: Vector<6>,
    /// Stride index (touchdowns so far).
    pub stride: u64,
    /// Floor height (m).
    pub floor: f64,
}

impl SpatialApex {
    /// Horizontal speed ‖(ẋ, ẏ)‖ (m/s).
    pub fn speed(&self) -> f64 {
        self.x[3].hypot(self.x[4])
    }
    /// Heading ψ = atan2(ẏ, ẋ) (rad).
    pub fn heading(&self) -> f64 {
        heading(&velocity(&self.x))
    }
    /// Apex height above the floor (m).
    pub fn height(&self) -> f64 {
        self.x[2] - self.floor
    }
}

/// A snapshot of the spatial template at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialSample {
    /// Time (s).
    pub t: f64,
    /// Phase.
    pub phase: Phase,
    /// Stride index.
    pub stride: u64,
    /// State (x, y, z, ẋ, ẏ, ż).
    pub x: Vector<6>,
    /// Contact point in stance, the placement's foot point in flight.
    pub foot: Vec3,
    /// Leg length ℓ (m; ℓ0 in flight).
    pub leg_length: f64,
    /// Unit leg direction from the foot to the centre of mass (in flight: minus the placement
    /// direction, the leg the robot should hold out).
    pub leg_direction: Vec3,
    /// Compression s (m; 0 in flight).
    pub compression: f64,
    /// Compression rate ṡ (m/s; 0 in flight).
    pub compression_rate: f64,
    /// Leg force on the centre of mass (N; zero in flight).
    pub force: Vec3,
    /// Leg stiffness m·ω² (N/m).
    pub stiffness: f64,
    /// Instantaneous damping m·ω·ε·(s⁴/δ² − s²) (N·s/m), eq. (15).
    pub damping: f64,
    /// Rest length ℓ0 (m).
    pub rest_length: f64,
    /// Amplitude δ (m) in force.
    pub amplitude: f64,
    /// Energy regulation ε (1/m²) in force.
    pub energy_regulation: f64,
    /// Heading ψ of the velocity now (rad, unwrapped from the start).
    pub heading: f64,
    /// Steering offset φ of the leg placement in force (rad).
    pub steering: f64,
    /// Horizontal speed at the last apex (m/s; NaN before the first).
    pub last_apex_speed: f64,
}

impl SpatialSample {
    /// The template's state in `sim` now ([`SpatialSim::sample`]).
    pub(super) fn of(sim: &SpatialSim) -> Self {
        let p = sim.params();
        let (x, foot) = (sim.state(), sim.foot_point());
        let (leg, force, damping) = match sim.phase() {
            Phase::Stance => {
                let stance = SpatialStance::new(p, foot);
                let leg = stance.leg(x);
                (leg, stance.force(x), leg_damping(p, leg.compression))
            }
            Phase::Flight => {
                let d = sim.placement().direction(p, &velocity(x));
                let leg = SpatialLeg {
                    length: p.leg_length,
                    direction: -d,
                    compression: 0.0,
                    compression_rate: 0.0,
                };
                (leg, Vec3::zeros(), 0.0)
            }
        };
        SpatialSample {
            t: sim.t(),
            phase: sim.phase(),
            stride: sim.stride(),
            x: *x,
            foot,
            leg_length: leg.length,
            leg_direction: leg.direction,
            compression: leg.compression,
            compression_rate: leg.compression_rate,
            force,
            stiffness: p.stiffness,
            damping,
            rest_length: p.leg_length,
            amplitude: p.amplitude,
            energy_regulation: p.energy_regulation,
            heading: sim.heading(),
            steering: sim.placement().steering(),
            last_apex_speed: sim.last_apex_speed(),
        }
    }
}
