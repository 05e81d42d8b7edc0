//! What the running simulator records and reports besides events: the [`StanceRecord`] of each
//! stance (the gait metrics of Table III), the [`ApexState`] (a point of the Poincaré section)
//! and the [`Sample`] of the template at one instant (what the node publishes every tick).

use super::{Phase, RunningSim};
use crate::math::{Vec2, Vector};
use crate::model::running::{LegKinematics, Stance, leg_damping, vbla_direction};

/// What one stance looked like (for the gait metrics of Table III).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct StanceRecord {
    /// Touchdown time (s).
    pub t_touchdown: f64,
    /// Liftoff time (s; NaN while the stance lasts).
    pub t_liftoff: f64,
    /// State at touchdown.
    pub touchdown_state: Vector<4>,
    /// State at liftoff.
    pub liftoff_state: Vector<4>,
    /// Contact point.
    pub foot: Vec2,
    /// Largest compression Δℓ (m).
    pub max_compression: f64,
    /// Time of the largest compression (s).
    pub t_max_compression: f64,
    /// Largest leg-force magnitude (N).
    pub peak_force: f64,
    /// Leg angle to the horizontal at touchdown (rad).
    pub touchdown_angle: f64,
}

impl StanceRecord {
    /// Contact time t_c (s).
    pub fn contact_time(&self) -> f64 {
        self.t_liftoff - self.t_touchdown
    }

    /// Marks what only the monitors fill as unknown (NaN), under [`StanceMonitors::None`](super::StanceMonitors::None).
    pub(super) fn without_monitors(self) -> Self {
        Self {
            max_compression: f64::NAN,
            t_max_compression: f64::NAN,
            peak_force: f64::NAN,
            ..self
        }
    }
}

/// An apex (a point of the Poincaré section Σ, §V).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApexState {
    /// Apex time (s).
    pub t: f64,
    /// World state (x, ẋ, y, 0).
    pub x: Vector<4>,
    /// Centre-of-mass position at the last touchdown.
    pub touchdown_position: Vec2,
    /// Floor height (m).
    pub floor: f64,
}

impl ApexState {
    /// The paper's X = (x, ẋ, y, ẏ), measured from the position at the last touchdown (§V).
    pub fn relative(&self) -> Vector<4> {
        Vector::<4>::new(
            self.x[0] - self.touchdown_position.x,
            self.x[1],
            self.x[2] - self.touchdown_position.y,
            self.x[3],
        )
    }
    /// Forward speed ẋ (m/s).
    pub fn speed(&self) -> f64 {
        self.x[1]
    }
    /// Absolute apex height above the floor (m).
    pub fn height(&self) -> f64 {
        self.x[2] - self.floor
    }
}

/// A snapshot of the template at one instant (what the node publishes every tick).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Phase.
    pub phase: Phase,
    /// Stride index.
    pub stride: u64,
    /// State (x, ẋ, y, ẏ).
    pub x: Vector<4>,
    /// Contact point in stance, VBLA foot point in flight.
    pub foot: Vec2,
    /// Leg length ℓ (m; ℓ0 in flight).
    pub leg_length: f64,
    /// Unit leg direction from foot to centre of mass.
    pub leg_direction: Vec2,
    /// Compression s (m; 0 in flight).
    pub compression: f64,
    /// Compression rate ṡ (m/s; 0 in flight).
    pub compression_rate: f64,
    /// Leg force on the centre of mass (N; zero in flight).
    pub force: Vec2,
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
    /// Forward speed at the last apex (m/s; NaN before the first).
    pub last_apex_speed: f64,
}

impl Sample {
    /// The template's state in `sim` now ([`RunningSim::sample`]).
    pub(super) fn of(sim: &RunningSim) -> Self {
        let p = sim.params();
        let (x, foot) = (sim.state(), sim.foot_point());
        let (leg, force, damping) = match sim.phase() {
            Phase::Stance => {
                let leg = LegKinematics::new(p, &foot, x);
                let stance = Stance::new(p, foot);
                (leg, stance.force(x), leg_damping(p, leg.compression))
            }
            Phase::Flight => {
                let o = vbla_direction(p, x[1], x[3]);
                let leg = LegKinematics {
                    length: p.leg_length,
                    direction: -o,
                    compression: 0.0,
                    compression_rate: 0.0,
                };
                (leg, Vec2::zeros(), 0.0)
            }
        };
        Sample {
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
            last_apex_speed: sim.last_apex_speed(),
        }
    }
}
