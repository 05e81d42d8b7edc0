//! The planar spring-mass (SLIP) model of Geyer, Seyfarth & Blickhan (2005), §2.1 and Fig. 1.
//!
//! A point mass m on a massless linear leg spring (stiffness k, rest length ℓ0). In flight the
//! body is ballistic and the leg is held at the fixed angle of attack α0 to the ground, so
//! touchdown is y = ℓ0·sin α0 while descending; in stance the foot is fixed and
//! m·p̈ = k·(ℓ0 − ℓ)·û − m·g·ŷ (the Lagrangian of eq. 1); liftoff is the leg reaching ℓ0 again
//! while lengthening; the apex (ẏ = 0 in flight) is the Poincaré section (§2.2).
//!
//! Stance states are Cartesian, (x, ẋ, y, ẏ), with the foot at the origin of the stance frame;
//! the paper's polar coordinates (r, φ) are measured at the foot from the forward ground
//! direction, so φ_TD = π − α0 and forward running sweeps φ downwards (φ̇ < 0, Δφ < 0).
//!
//! Pure code: no integration (see [`crate::analysis::slip`]), no allocation, no I/O.

use crate::math::{Vec2, Vector};
use crate::model::{CrossingDirection, Guard, ModelError, VectorField, check};

/// Validated parameters of the SLIP (Fig. 1; the paper's human: m = 80 kg, ℓ0 = 1 m, g = 9.81).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SlipParams {
    /// Mass m (kg).
    pub mass: f64,
    /// Leg stiffness k (N/m).
    pub stiffness: f64,
    /// Leg rest length ℓ0 (m).
    pub leg_length: f64,
    /// Angle of attack α0 (rad), the leg angle to the ground held in flight, in (0, π/2).
    pub angle_of_attack: f64,
    /// Gravity g (m/s²).
    pub gravity: f64,
}

impl SlipParams {
    /// Validates every parameter: m, k, ℓ0, g > 0 and finite; α0 ∈ (0, π/2) rad.
    pub fn new(
        mass: f64,
        stiffness: f64,
        leg_length: f64,
        angle_of_attack: f64,
        gravity: f64,
    ) -> Result<Self, ModelError> {
        check("mass", mass, mass > 0.0, "must be > 0 kg")?;
        check("stiffness", stiffness, stiffness > 0.0, "must be > 0 N/m")?;
        check("leg_length", leg_length, leg_length > 0.0, "must be > 0 m")?;
        check(
            "angle_of_attack",
            angle_of_attack,
            angle_of_attack > 0.0 && angle_of_attack < std::f64::consts::FRAC_PI_2,
            "must be in (0, π/2) rad, i.e. (0°, 90°)",
        )?;
        check("gravity", gravity, gravity > 0.0, "must be > 0 m/s²")?;
        Ok(Self {
            mass,
            stiffness,
            leg_length,
            angle_of_attack,
            gravity,
        })
    }

    /// Like [`new`](Self::new) with the angle of attack in degrees, in (0°, 90°).
    pub fn with_degrees(
        mass: f64,
        stiffness: f64,
        leg_length: f64,
        angle_of_attack_deg: f64,
        gravity: f64,
    ) -> Result<Self, ModelError> {
        check(
            "angle_of_attack",
            angle_of_attack_deg,
            angle_of_attack_deg > 0.0 && angle_of_attack_deg < 90.0,
            "must be in (0°, 90°)",
        )?;
        Self::new(
            mass,
            stiffness,
            leg_length,
            angle_of_attack_deg.to_radians(),
            gravity,
        )
    }

    /// Re-validates a value changed field by field.
    pub fn validated(self) -> Result<Self, ModelError> {
        Self::new(
            self.mass,
            self.stiffness,
            self.leg_length,
            self.angle_of_attack,
            self.gravity,
        )
    }

    /// The paper's human (§4.4, Fig. 5): m = 80 kg, ℓ0 = 1 m, g = 9.81 m/s².
    pub fn human(stiffness: f64, angle_of_attack_deg: f64) -> Result<Self, ModelError> {
        Self::with_degrees(80.0, stiffness, 1.0, angle_of_attack_deg, 9.81)
    }

    /// Touchdown height ℓ0·sin α0 (m; eq. 24): the lowest apex from which the leg can land.
    #[inline]
    pub fn touchdown_height(&self) -> f64 {
        self.leg_length * self.angle_of_attack.sin()
    }

    /// Dimensionless stiffness k̃ = k·ℓ0/(m·g) (eq. 28).
    #[inline]
    pub fn dimensionless_stiffness(&self) -> f64 {
        self.stiffness * self.leg_length / (self.mass * self.gravity)
    }

    /// Stiffness k = k̃·m·g/ℓ0 (N/m) for a dimensionless k̃ (eq. 28, §4.4).
    #[inline]
    pub fn stiffness_from_dimensionless(k_tilde: f64, mass: f64, leg_length: f64, g: f64) -> f64 {
        k_tilde * mass * g / leg_length
    }

    /// System energy E_s = m/2·ẋ² + m·g·y (J) at an apex of height y and speed ẋ (Fig. 5).
    #[inline]
    pub fn system_energy(&self, apex_height: f64, speed: f64) -> f64 {
        0.5 * self.mass * speed * speed + self.mass * self.gravity * apex_height
    }

    /// Dimensionless system energy Ẽs = E_s/(m·g·ℓ0) (eq. 28).
    #[inline]
    pub fn dimensionless_energy(&self, energy: f64) -> f64 {
        energy / (self.mass * self.gravity * self.leg_length)
    }

    /// Apex forward speed ẋ = √(2/m·(E_s − m·g·y)) (eqs. 24, 27), if E_s ≥ m·g·y.
    #[inline]
    pub fn apex_speed(&self, energy: f64, apex_height: f64) -> Option<f64> {
        let v2 = 2.0 / self.mass * (energy - self.mass * self.gravity * apex_height);
        (v2 >= 0.0).then(|| v2.sqrt())
    }

    /// The flight from an apex (height y, speed ẋ) to touchdown in closed form, eq. (24):
    /// ẋ_TD = ẋ, y_TD = ℓ0·sin α0, ẏ_TD = −√(2g·(y − y_TD)). `None` if y < ℓ0·sin α0 (the leg
    /// would already be in the ground).
    pub fn touchdown(&self, apex_height: f64, speed: f64) -> Option<Touchdown> {
        let y_td = self.touchdown_height();
        let drop = apex_height - y_td;
        if !(drop >= 0.0 && speed.is_finite()) {
            return None;
        }
        let vy = -(2.0 * self.gravity * drop).sqrt();
        Some(Touchdown {
            flight_time: -vy / self.gravity,
            velocity: Vec2::new(speed, vy),
            polar: Polar::at_touchdown(self, speed, vy),
        })
    }

    /// The stance-frame state at touchdown (foot at the origin): p = ℓ0·(−cos α0, sin α0).
    pub fn stance_start(&self, velocity: Vec2) -> Vector<4> {
        let (s, c) = self.angle_of_attack.sin_cos();
        Vector::<4>::new(
            -self.leg_length * c,
            velocity.x,
            self.leg_length * s,
            velocity.y,
        )
    }

    /// The apex after a liftoff at the stance-frame state `x`, eq. (25): ẋ_{i+1} = ẋ_TO and
    /// y_{i+1} = y_TO + ẏ_TO²/(2g). Returns (height, speed).
    #[inline]
    pub fn apex_after_liftoff(&self, x: &Vector<4>) -> (f64, f64) {
        (x[2] + x[3] * x[3] / (2.0 * self.gravity), x[1])
    }
}

/// The touchdown reached from an apex (eq. 24).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Touchdown {
    /// Flight time from the apex (s).
    pub flight_time: f64,
    /// Velocity (ẋ, ẏ) at touchdown (m/s).
    pub velocity: Vec2,
    /// The same state in the polar coordinates of Fig. 1.
    pub polar: Polar,
}

/// A stance state in the polar coordinates of Fig. 1: leg length r, angle φ from the forward
/// ground direction at the foot, and their rates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polar {
    /// Leg length r (m).
    pub r: f64,
    /// ṙ (m/s).
    pub r_dot: f64,
    /// φ (rad).
    pub phi: f64,
    /// φ̇ (rad/s).
    pub phi_dot: f64,
}

impl Polar {
    /// The touchdown state of eq. (24): r = ℓ0, φ = π − α0, ṙ = ẋ·cos φ + ẏ·sin φ,
    /// φ̇ = (ẏ·cos φ − ẋ·sin φ)/ℓ0.
    #[inline]
    pub fn at_touchdown(params: &SlipParams, vx: f64, vy: f64) -> Self {
        let (s, c) = params.angle_of_attack.sin_cos();
        // cos φ = −cos α0, sin φ = sin α0.
        Self {
            r: params.leg_length,
            r_dot: -vx * c + vy * s,
            phi: std::f64::consts::PI - params.angle_of_attack,
            phi_dot: (-vy * c - vx * s) / params.leg_length,
        }
    }

    /// Polar coordinates of a stance-frame state (foot at the origin).
    #[inline]
    pub fn from_cartesian(x: &Vector<4>) -> Self {
        let r = x[0].hypot(x[2]);
        Self {
            r,
            r_dot: (x[0] * x[1] + x[2] * x[3]) / r,
            phi: x[2].atan2(x[0]),
            phi_dot: (x[0] * x[3] - x[2] * x[1]) / (r * r),
        }
    }

    /// The Cartesian stance-frame state, the first map of eq. (25):
    /// ẋ = ṙ·cos φ − r·φ̇·sin φ, y = r·sin φ, ẏ = ṙ·sin φ + r·φ̇·cos φ.
    #[inline]
    pub fn to_cartesian(&self) -> Vector<4> {
        let (s, c) = self.phi.sin_cos();
        Vector::<4>::new(
            self.r * c,
            self.r_dot * c - self.r * self.phi_dot * s,
            self.r * s,
            self.r_dot * s + self.r * self.phi_dot * c,
        )
    }
}

/// The stance vector field, eq. (1): p̈ = (k/m)·(ℓ0 − ℓ)·û − g·ŷ about the foot at the origin.
#[derive(Clone, Copy, Debug)]
pub struct SlipStance {
    /// k/m = ω0² (1/s²).
    stiffness_per_mass: f64,
    /// ℓ0 (m).
    leg_length: f64,
    /// g (m/s²).
    gravity: f64,
}

impl SlipStance {
    /// The stance of `params` (foot at the origin of the stance frame).
    pub fn new(params: &SlipParams) -> Self {
        Self {
            stiffness_per_mass: params.stiffness / params.mass,
            leg_length: params.leg_length,
            gravity: params.gravity,
        }
    }

    /// Leg compression ℓ0 − ℓ (m) at the stance-frame state `x`.
    #[inline]
    pub fn compression(&self, x: &Vector<4>) -> f64 {
        self.leg_length - x[0].hypot(x[2])
    }
}

impl VectorField<4> for SlipStance {
    #[inline]
    fn rhs(&self, _t: f64, x: &Vector<4>) -> Vector<4> {
        let l = x[0].hypot(x[2]);
        // (k/m)·(ℓ0 − ℓ)/ℓ times p = (k/m)·(ℓ0 − ℓ)·û.
        let f = self.stiffness_per_mass * (self.leg_length - l) / l;
        Vector::<4>::new(x[1], f * x[0], x[3], f * x[2] - self.gravity)
    }
}

/// Liftoff guard: the leg reaches ℓ0 while lengthening (compression from > 0 to ≤ 0).
#[derive(Clone, Copy, Debug)]
pub struct SlipLiftoffGuard<'a>(pub &'a SlipStance);

impl Guard<4> for SlipLiftoffGuard<'_> {
    fn value(&self, _t: f64, x: &Vector<4>) -> f64 {
        self.0.compression(x)
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::PositiveToNonPositive
    }
}

/// Maximum-compression monitor: ṙ (here r·ṙ = pᵀṗ) from < 0 to ≥ 0.
#[derive(Clone, Copy, Debug)]
pub struct SlipMaxCompressionGuard;

impl Guard<4> for SlipMaxCompressionGuard {
    fn value(&self, _t: f64, x: &Vector<4>) -> f64 {
        x[0] * x[1] + x[2] * x[3]
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::NegativeToNonNegative
    }
}

/// Ground guard: the centre of mass reaches the ground (y from > 0 to ≤ 0): a fall.
#[derive(Clone, Copy, Debug)]
pub struct SlipGroundGuard;

impl Guard<4> for SlipGroundGuard {
    fn value(&self, _t: f64, x: &Vector<4>) -> f64 {
        x[2]
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::PositiveToNonPositive
    }
}

/// Touchdown guard in flight: y − ℓ0·sin α0 from > 0 to ≤ 0 (descending). Flight is solved in
/// closed form by [`SlipParams::touchdown`]; the guard states the same event for integrators.
#[derive(Clone, Copy, Debug)]
pub struct SlipTouchdownGuard {
    /// ℓ0·sin α0 (m).
    pub height: f64,
}

impl Guard<4> for SlipTouchdownGuard {
    fn value(&self, _t: f64, x: &Vector<4>) -> f64 {
        x[2] - self.height
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::PositiveToNonPositive
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polar_round_trip_and_touchdown_state() {
        let p = SlipParams::human(11_000.0, 60.0).unwrap();
        let td = p.touchdown(1.0, 5.0).unwrap();
        let x = p.stance_start(td.velocity);
        let q = Polar::from_cartesian(&x);
        assert!((q.r - td.polar.r).abs() < 1e-15);
        assert!((q.r_dot - td.polar.r_dot).abs() < 1e-14);
        assert!((q.phi - td.polar.phi).abs() < 1e-15);
        assert!((q.phi_dot - td.polar.phi_dot).abs() < 1e-14);
        let back = q.to_cartesian();
        assert!((back - x).norm() < 1e-14);
        assert!(td.polar.r_dot < 0.0 && td.polar.phi_dot < 0.0);
    }

    #[test]
    fn no_force_at_rest_length() {
        let p = SlipParams::human(11_000.0, 60.0).unwrap();
        let st = SlipStance::new(&p);
        let x = p.stance_start(Vec2::new(5.0, -1.0));
        let f = st.rhs(0.0, &x);
        assert!(f[1].abs() < 1e-12 && (f[3] + p.gravity).abs() < 1e-12);
    }
}
