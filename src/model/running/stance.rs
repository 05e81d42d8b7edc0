//! Stance: the leg spring with quartic energy regulation, eqs. (14)–(15), about a fixed foot.
//!
//! State x = (x, ẋ, y, ẏ) of the centre of mass in the world (x forward, y up: ROS z).

use super::RunningParams;
use crate::math::Matrix;
use crate::math::{Vec2, Vector, mul_add_when};
use crate::model::{CrossingDirection, Guard, Linearization, VectorField};
use nalgebra::Matrix2;

/// Leg geometry in stance (§V): ℓ = ‖p − p_χ‖, û = (p − p_χ)/ℓ, s = ℓ0 − ℓ, ṡ = −ûᵀṗ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegKinematics {
    /// Leg length ℓ (m).
    pub length: f64,
    /// Unit leg direction û, from the foot to the centre of mass.
    pub direction: Vec2,
    /// Compression s = ℓ0 − ℓ (m).
    pub compression: f64,
    /// Compression rate ṡ (m/s).
    pub compression_rate: f64,
}

impl LegKinematics {
    /// The leg from the foot point `foot` to the state `x`.
    #[inline]
    pub fn new(params: &RunningParams, foot: &Vec2, x: &Vector<4>) -> Self {
        let d = Vec2::new(x[0] - foot.x, x[2] - foot.y);
        let length2 = d.norm_squared();
        let length = length2.sqrt();
        // 1/ℓ = ℓ·(1/ℓ²): one division, beside the square root.
        let direction = d * (length * (1.0 / length2));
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

/// The instantaneous damping of eq. (15), m·ω·ε·(s⁴/δ² − s²) (N·s/m).
#[inline]
pub fn leg_damping(params: &RunningParams, compression: f64) -> f64 {
    params.mass * params.omega() * params.energy_regulation * quartic(params.amplitude, compression)
}

/// The magnitude of the leg force along û, eq. (15): m·ω·ε·(s⁴/δ² − s²)·ṡ + m·ω²·s (N).
#[inline]
pub fn leg_force(params: &RunningParams, compression: f64, compression_rate: f64) -> f64 {
    leg_damping(params, compression) * compression_rate + params.stiffness * compression
}

/// The stance vector field of eq. (14): m·p̈ = f − m·g, with f of eq. (15) about a fixed foot.
///
/// Built by [`Stance::new`], which precomputes the per-stance constants of eq. (15) divided by
/// the mass (ω·ε, 1/δ², ω² = k/m) so that an evaluation costs one square root and no `powf`.
#[derive(Clone, Copy, Debug)]
pub struct Stance<'a> {
    /// Model parameters.
    pub params: &'a RunningParams,
    /// Contact point p_χ fixed at touchdown.
    pub foot: Vec2,
    /// ω·ε = (m·ω·ε)/m, the damping coefficient of eq. (15) per unit mass (1/(m²·s)).
    damping_per_mass: f64,
    /// 1/δ² (1/m²).
    inv_amplitude2: f64,
    /// ω² = k/m, the stiffness per unit mass (1/s²).
    stiffness_per_mass: f64,
    /// 1/(2ℓ0), the liftoff guard's scale (1/m).
    inv_two_leg_length: f64,
}

impl<'a> Stance<'a> {
    /// The stance about the contact point `foot` with the parameters `params`.
    pub fn new(params: &'a RunningParams, foot: Vec2) -> Self {
        Self {
            params,
            foot,
            damping_per_mass: params.omega() * params.energy_regulation,
            inv_amplitude2: 1.0 / (params.amplitude * params.amplitude),
            stiffness_per_mass: params.stiffness / params.mass,
            inv_two_leg_length: 0.5 / params.leg_length,
        }
    }

    /// h(s)/ε = s⁴/δ² − s², the quartic energy function without ε (Fig. 1), with 1/δ² precomputed.
    #[inline]
    fn quartic(&self, s: f64) -> f64 {
        self.quartic_when(crate::math::FUSED, s)
    }

    /// [`quartic`](Self::quartic), its multiply–add fused if `fused`.
    #[inline(always)]
    fn quartic_when(&self, fused: bool, s: f64) -> f64 {
        let s2 = s * s;
        mul_add_when(fused, s2 * s2, self.inv_amplitude2, -s2)
    }

    /// The leg-force magnitude of eq. (15) divided by m:
    /// F/m = ω·ε·(s⁴/δ² − s²)·ṡ + ω²·s (m/s²).
    #[inline]
    fn force_per_mass(&self, compression: f64, compression_rate: f64) -> f64 {
        self.damping_per_mass * self.quartic(compression) * compression_rate
            + self.stiffness_per_mass * compression
    }

    /// The leg force vector f on the centre of mass (N).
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
        let f_m = self.force_per_mass(s, sd);
        let h = self.quartic(s);
        let dh = 4.0 * s * s * s * self.inv_amplitude2 - 2.0 * s;
        // s̈ = −(|v|² − ṡ²)/ℓ − ûᵀa, with ûᵀa = F/m − g·û_y.
        let v2 = x[1] * x[1] + x[3] * x[3];
        let u_a = f_m - p.gravity * leg.direction.y;
        let sdd = -(v2 - sd * sd) / leg.length - u_a;
        // dF/dt = k·ṡ + m·ω·ε·(h'(s)·ṡ² + h(s)·s̈).
        p.stiffness * sd + p.mass * self.damping_per_mass * (dh * sd * sd + h * sdd)
    }
}

impl VectorField<4> for Stance<'_> {
    #[inline]
    fn rhs(&self, _t: f64, x: &Vector<4>) -> Vector<4> {
        self.acceleration_field::<{ crate::math::FUSED }>(x)
    }
}

/// The same stance field with its multiply–adds fused, for code compiled with FMA (the
/// simulator's run-time dispatch on CPUs that have it); the trajectory differs from
/// [`Stance`]'s only by rounding.
#[derive(Clone, Copy, Debug)]
pub struct FusedStance<'a>(pub Stance<'a>);

impl VectorField<4> for FusedStance<'_> {
    #[inline(always)]
    fn fused_multiply_add(&self) -> bool {
        true
    }
    #[inline]
    fn rhs(&self, _t: f64, x: &Vector<4>) -> Vector<4> {
        self.0.acceleration_field::<true>(x)
    }
}

impl Stance<'_> {
    /// f(x) of eq. (14), with its multiply–adds fused if `FUSED`.
    #[inline(always)]
    fn acceleration_field<const FUSED: bool>(&self, x: &Vector<4>) -> Vector<4> {
        // p̈ = (F/m)·û − g = κ·P − g with κ = (F/m)/ℓ and P = p − p_χ, eq. (14) divided by m.
        // This is the integrator's critical path: 1/ℓ = ℓ·(1/ℓ²) lets the division run
        // alongside the square root, and κ = h(s)·(ω·ε·ṡ/ℓ) + ω²·s/ℓ puts the quartic h(s), the
        // longest chain, one multiply–add from the end.
        let fma = |a: f64, b: f64, c: f64| mul_add_when(FUSED, a, b, c);
        let (dx, dy) = (x[0] - self.foot.x, x[2] - self.foot.y);
        let l2 = fma(dx, dx, dy * dy);
        let l = l2.sqrt();
        let inv_l2 = 1.0 / l2;
        let radial_speed = fma(dx, x[1], dy * x[3]);
        let inv_l = l * inv_l2;
        let s = self.params.leg_length - l;
        let damping_rate = self.damping_per_mass * (-radial_speed * inv_l2);
        let quartic = self.quartic_when(FUSED, s);
        let kappa = fma(quartic, damping_rate, self.stiffness_per_mass * s * inv_l);
        Vector::<4>::new(x[1], kappa * dx, x[3], fma(kappa, dy, -self.params.gravity))
    }
}

impl Linearization<4> for Stance<'_> {
    /// ∂f/∂x of eq. (14): with ℓ, û, s = ℓ0 − ℓ, ṡ = −ûᵀv and F/m = ω·ε·h(s)·ṡ + ω²·s,
    /// ∂a/∂p = û(F_s ∂s/∂p + F_ṡ ∂ṡ/∂p)/m + (F/m)(I − ûûᵀ)/ℓ and ∂a/∂v = −(F_ṡ/m)ûûᵀ, where
    /// ∂s/∂p = −ûᵀ, ∂ṡ/∂p = −vᵀ(I − ûûᵀ)/ℓ.
    fn dfdx(&self, _t: f64, x: &Vector<4>) -> Matrix<4> {
        let leg = LegKinematics::new(self.params, &self.foot, x);
        let (s, sd, l, u) = (
            leg.compression,
            leg.compression_rate,
            leg.length,
            leg.direction,
        );
        let v = Vec2::new(x[1], x[3]);
        let f_m = self.force_per_mass(s, sd);
        let dh = 4.0 * s * s * s * self.inv_amplitude2 - 2.0 * s;
        let fs = self.stiffness_per_mass + self.damping_per_mass * dh * sd; // ∂(F/m)/∂s
        let fsd = self.damping_per_mass * self.quartic(s); // ∂(F/m)/∂ṡ
        let proj = Matrix2::identity() - u * u.transpose(); // I − ûûᵀ
        let ds_dp = -u.transpose();
        let dsd_dp = -(v.transpose() * proj) / l;
        let da_dp = u * (ds_dp * fs + dsd_dp * fsd) + proj * (f_m / l);
        let da_dv = -(u * u.transpose()) * fsd;
        // State order (x, ẋ, y, ẏ): p = (0, 2), v = (1, 3).
        let mut j = Matrix::<4>::zeros();
        j[(0, 1)] = 1.0;
        j[(2, 3)] = 1.0;
        for (r, ar) in [(1, 0), (3, 1)] {
            j[(r, 0)] = da_dp[(ar, 0)];
            j[(r, 2)] = da_dp[(ar, 1)];
            j[(r, 1)] = da_dv[(ar, 0)];
            j[(r, 3)] = da_dv[(ar, 1)];
        }
        j
    }
}

/// Liftoff guard: s = 0 with ṡ < 0 (s from positive to non-positive).
///
/// Its value is (ℓ0² − ℓ²)/(2ℓ0) = s·(ℓ0 + ℓ)/(2ℓ0): the sign and zero of s, and s itself to
/// first order at liftoff, without a square root (this guard is evaluated at every step).
#[derive(Clone, Copy, Debug)]
pub struct LiftoffGuard<'a>(pub &'a Stance<'a>);

impl Guard<4> for LiftoffGuard<'_> {
    fn value(&self, _t: f64, x: &Vector<4>) -> f64 {
        let (dx, dy) = (x[0] - self.0.foot.x, x[2] - self.0.foot.y);
        let l0 = self.0.params.leg_length;
        (l0 * l0 - (dx * dx + dy * dy)) * self.0.inv_two_leg_length
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::PositiveToNonPositive
    }
}

/// Maximum-compression monitor: ṡ from positive to non-positive (mid-stance).
#[derive(Clone, Copy, Debug)]
pub struct MaxCompressionGuard<'a>(pub &'a Stance<'a>);

impl Guard<4> for MaxCompressionGuard<'_> {
    /// ℓ·ṡ = −(p − p_χ)ᵀṗ: the sign and zero of ṡ (ℓ > 0) without a square root or division.
    fn value(&self, _t: f64, x: &Vector<4>) -> f64 {
        -((x[0] - self.0.foot.x) * x[1] + (x[2] - self.0.foot.y) * x[3])
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::PositiveToNonPositive
    }
}

/// Peak-force monitor: dF/dt from positive to non-positive (a local maximum of the leg force).
#[derive(Clone, Copy, Debug)]
pub struct PeakForceGuard<'a>(pub &'a Stance<'a>);

impl Guard<4> for PeakForceGuard<'_> {
    fn value(&self, _t: f64, x: &Vector<4>) -> f64 {
        self.0.force_rate(x)
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::PositiveToNonPositive
    }
}

/// Fall guard: the centre of mass reaches the floor (height from positive to non-positive).
#[derive(Clone, Copy, Debug)]
pub struct FallGuard {
    /// Floor height (m).
    pub floor: f64,
}

impl Guard<4> for FallGuard {
    fn value(&self, _t: f64, x: &Vector<4>) -> f64 {
        x[2] - self.floor
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::PositiveToNonPositive
    }
}
