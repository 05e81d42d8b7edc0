//! Stance: the leg spring with quartic energy regulation, eqs. (14)–(15), about a fixed foot.
//!
//! State x = (x, ẋ, y, ẏ) of the centre of mass in the world (x forward, y up: ROS z).

use super::RunningParams;
use crate::math::{Vec2, Vector};
use crate::model::{Crossing, Guard, VectorField};

/// Leg geometry in stance (§V): ℓ = ‖p − p_χ‖, û = (p − p_χ)/ℓ, s = ℓ0 − ℓ, ṡ = −ûᵀṗ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegKinematics {
    /// Leg length ℓ [m].
    pub length: f64,
    /// Unit leg direction û, from the foot to the centre of mass.
    pub direction: Vec2,
    /// Compression s = ℓ0 − ℓ [m].
    pub compression: f64,
    /// Compression rate ṡ [m/s].
    pub compression_rate: f64,
}

impl LegKinematics {
    /// The leg from the foot point `foot` to the state `x`.
    #[inline]
    pub fn new(params: &RunningParams, foot: &Vec2, x: &Vector<4>) -> Self {
        let d = Vec2::new(x[0] - foot.x, x[2] - foot.y);
        let length = d.norm();
        let direction = d / length;
        let compression = params.leg_length - length;
        let compression_rate = -(direction.x * x[1] + direction.y * x[3]);
        Self {
            length,
            direction,
            compression,
            compression_rate,
        }
    }
}

/// h(s)/ε = s⁴/δ² − s², the quartic energy function without ε (Fig. 1).
#[inline]
fn quartic(delta: f64, s: f64) -> f64 {
    let s2 = s * s;
    s2 * s2 / (delta * delta) - s2
}

/// The instantaneous damping of eq. (15), m·ω·ε·(s⁴/δ² − s²) [N·s/m].
#[inline]
pub fn leg_damping(params: &RunningParams, compression: f64) -> f64 {
    params.mass * params.omega() * params.energy_regulation * quartic(params.amplitude, compression)
}

/// The magnitude of the leg force along û, eq. (15): m·ω·ε·(s⁴/δ² − s²)·ṡ + m·ω²·s [N].
#[inline]
pub fn leg_force(params: &RunningParams, compression: f64, compression_rate: f64) -> f64 {
    leg_damping(params, compression) * compression_rate + params.stiffness * compression
}

/// The stance vector field of eq. (14): m·p̈ = f − m·g, with f of eq. (15) about a fixed foot.
#[derive(Clone, Copy, Debug)]
pub struct Stance<'a> {
    /// Model parameters.
    pub params: &'a RunningParams,
    /// Contact point p_χ fixed at touchdown.
    pub foot: Vec2,
}

impl Stance<'_> {
    /// The leg force vector f on the centre of mass [N].
    #[inline]
    pub fn force(&self, x: &Vector<4>) -> Vec2 {
        let leg = LegKinematics::new(self.params, &self.foot, x);
        leg.direction * leg_force(self.params, leg.compression, leg.compression_rate)
    }

    /// Time derivative of the scalar leg force, dF/dt, along the flow (for the peak-force event).
    pub fn force_rate(&self, x: &Vector<4>) -> f64 {
        let p = self.params;
        let leg = LegKinematics::new(p, &self.foot, x);
        let (s, sd) = (leg.compression, leg.compression_rate);
        let f = leg_force(p, s, sd);
        let w = p.omega();
        let d2 = p.amplitude * p.amplitude;
        let h = quartic(p.amplitude, s);
        let dh = 4.0 * s * s * s / d2 - 2.0 * s;
        // s̈ = −(|v|² − ṡ²)/ℓ − ûᵀa, with ûᵀa = F/m − g·û_y.
        let v2 = x[1] * x[1] + x[3] * x[3];
        let u_a = f / p.mass - p.gravity * leg.direction.y;
        let sdd = -(v2 - sd * sd) / leg.length - u_a;
        p.stiffness * sd + p.mass * w * p.energy_regulation * (dh * sd * sd + h * sdd)
    }
}

impl VectorField<4> for Stance<'_> {
    #[inline]
    fn rhs(&self, _t: f64, x: &Vector<4>) -> Vector<4> {
        let a = self.force(x) / self.params.mass;
        Vector::<4>::new(x[1], a.x, x[3], a.y - self.params.gravity)
    }
}

/// Liftoff guard: s = 0 with ṡ < 0 (s from positive to non-positive).
#[derive(Clone, Copy, Debug)]
pub struct LiftoffGuard<'a>(pub &'a Stance<'a>);

impl Guard<4> for LiftoffGuard<'_> {
    fn value(&self, _t: f64, x: &Vector<4>) -> f64 {
        LegKinematics::new(self.0.params, &self.0.foot, x).compression
    }
    fn direction(&self) -> Crossing {
        Crossing::PositiveToNonPositive
    }
}

/// Maximum-compression monitor: ṡ from positive to non-positive (mid-stance).
#[derive(Clone, Copy, Debug)]
pub struct MaxCompressionGuard<'a>(pub &'a Stance<'a>);

impl Guard<4> for MaxCompressionGuard<'_> {
    fn value(&self, _t: f64, x: &Vector<4>) -> f64 {
        LegKinematics::new(self.0.params, &self.0.foot, x).compression_rate
    }
    fn direction(&self) -> Crossing {
        Crossing::PositiveToNonPositive
    }
}

/// Peak-force monitor: dF/dt from positive to non-positive (a local maximum of the leg force).
#[derive(Clone, Copy, Debug)]
pub struct PeakForceGuard<'a>(pub &'a Stance<'a>);

impl Guard<4> for PeakForceGuard<'_> {
    fn value(&self, _t: f64, x: &Vector<4>) -> f64 {
        self.0.force_rate(x)
    }
    fn direction(&self) -> Crossing {
        Crossing::PositiveToNonPositive
    }
}

/// Fall guard: the centre of mass reaches the floor (height from positive to non-positive).
#[derive(Clone, Copy, Debug)]
pub struct FallGuard {
    /// Floor height [m].
    pub floor: f64,
}

impl Guard<4> for FallGuard {
    fn value(&self, _t: f64, x: &Vector<4>) -> f64 {
        x[2] - self.floor
    }
    fn direction(&self) -> Crossing {
        Crossing::PositiveToNonPositive
    }
}
