//! Stance in three dimensions: the leg force of eq. (15) along the leg from a fixed foot point on
//! the floor to the centre of mass, eq. (14) in space, with its Jacobian and its guards.
//!
//! State x = (x, y, z, ẋ, ẏ, ż) of the centre of mass in the world (REP-103 axes, z up). The
//! force magnitude is the planar model's [`leg_force`]: the law exists once. The force is
//! central about the foot and gravity is vertical, so the angular momentum about the vertical
//! through the foot is conserved in stance; a foot placed in the vertical plane of the velocity
//! keeps the whole stance in that plane, which is the planar model exactly.

use crate::math::{Matrix, Vec3, Vector};
use crate::model::running::{RunningParams, leg_force};
use crate::model::{CrossingDirection, Guard, Linearization, VectorField};
use nalgebra::Matrix3;

/// The position p of a spatial state.
#[inline]
pub fn position(x: &Vector<6>) -> Vec3 {
    Vec3::new(x[0], x[1], x[2])
}

/// The velocity ṗ of a spatial state.
#[inline]
pub fn velocity(x: &Vector<6>) -> Vec3 {
    Vec3::new(x[3], x[4], x[5])
}

/// The state (p, ṗ).
#[inline]
pub fn state(p: &Vec3, v: &Vec3) -> Vector<6> {
    Vector::<6>::new(p.x, p.y, p.z, v.x, v.y, v.z)
}

/// Leg geometry in stance (§V, in space): ℓ = ‖p − p_χ‖, û = (p − p_χ)/ℓ, s = ℓ0 − ℓ, ṡ = −ûᵀṗ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialLeg {
    /// Leg length ℓ (m).
    pub length: f64,
    /// Unit leg direction û, from the foot to the centre of mass.
    pub direction: Vec3,
    /// Compression s = ℓ0 − ℓ (m).
    pub compression: f64,
    /// Compression rate ṡ (m/s).
    pub compression_rate: f64,
}

impl SpatialLeg {
    /// The leg from the foot point `foot` to the state `x`.
    #[inline]
    pub fn new(params: &RunningParams, foot: &Vec3, x: &Vector<6>) -> Self {
        let d = position(x) - foot;
        let length = d.norm();
        let direction = d / length;
        Self {
            length,
            direction,
            compression: params.leg_length - length,
            compression_rate: -direction.dot(&velocity(x)),
        }
    }
}

/// The stance vector field of eq. (14) in space: m·p̈ = F(s, ṡ)·û − m·g·ẑ, F of eq. (15).
#[derive(Clone, Copy, Debug)]
pub struct SpatialStance<'a> {
    /// Model parameters.
    pub params: &'a RunningParams,
    /// Contact point p_χ fixed at touchdown (on the floor).
    pub foot: Vec3,
}

impl<'a> SpatialStance<'a> {
    /// The stance about the contact point `foot`.
    pub fn new(params: &'a RunningParams, foot: Vec3) -> Self {
        Self { params, foot }
    }

    /// The leg now.
    #[inline]
    pub fn leg(&self, x: &Vector<6>) -> SpatialLeg {
        SpatialLeg::new(self.params, &self.foot, x)
    }

    /// The leg force vector f on the centre of mass (N).
    #[inline]
    pub fn force(&self, x: &Vector<6>) -> Vec3 {
        let leg = self.leg(x);
        leg.direction * leg_force(self.params, leg.compression, leg.compression_rate)
    }

    /// ∂(F/m)/∂s and ∂(F/m)/∂ṡ of eq. (15), and F/m.
    #[inline]
    fn force_partials(&self, s: f64, sd: f64) -> (f64, f64, f64) {
        let p = self.params;
        let c = p.omega() * p.energy_regulation; // m·ω·ε / m
        let inv_d2 = 1.0 / (p.amplitude * p.amplitude);
        let h = s * s * s * s * inv_d2 - s * s;
        let dh = 4.0 * s * s * s * inv_d2 - 2.0 * s;
        let k_m = p.stiffness / p.mass;
        (k_m + c * dh * sd, c * h, leg_force(p, s, sd) / p.mass)
    }

    /// dF/dt along the flow (for the peak-force monitor): k·ṡ + m·ω·ε·(h′(s)·ṡ² + h(s)·s̈), with
    /// s̈ = −(‖ṗ‖² − ṡ²)/ℓ − ûᵀp̈.
    pub fn force_rate(&self, x: &Vector<6>) -> f64 {
        let p = self.params;
        let leg = self.leg(x);
        let (s, sd) = (leg.compression, leg.compression_rate);
        let (fs, fsd, f_m) = self.force_partials(s, sd);
        let v2 = velocity(x).norm_squared();
        let u_a = f_m - p.gravity * leg.direction.z;
        let sdd = -(v2 - sd * sd) / leg.length - u_a;
        // d(F/m)/dt = ∂(F/m)/∂s·ṡ + ∂(F/m)/∂ṡ·s̈.
        p.mass * (fs * sd + fsd * sdd)
    }
}

impl VectorField<6> for SpatialStance<'_> {
    #[inline]
    fn rhs(&self, _t: f64, x: &Vector<6>) -> Vector<6> {
        let p = self.params;
        let leg = self.leg(x);
        let a = leg.direction * (leg_force(p, leg.compression, leg.compression_rate) / p.mass);
        Vector::<6>::new(x[3], x[4], x[5], a.x, a.y, a.z - p.gravity)
    }
}

impl Linearization<6> for SpatialStance<'_> {
    /// ∂f/∂x of eq. (14) in space, as in the plane: ∂a/∂p = û(F_s ∂s/∂p + F_ṡ ∂ṡ/∂p)/m +
    /// (F/m)(I − ûûᵀ)/ℓ and ∂a/∂v = −(F_ṡ/m)ûûᵀ, with ∂s/∂p = −ûᵀ and ∂ṡ/∂p = −ṗᵀ(I − ûûᵀ)/ℓ.
    fn dfdx(&self, _t: f64, x: &Vector<6>) -> Matrix<6> {
        let leg = self.leg(x);
        let (l, u) = (leg.length, leg.direction);
        let (fs, fsd, f_m) = self.force_partials(leg.compression, leg.compression_rate);
        let v = velocity(x);
        let proj = Matrix3::identity() - u * u.transpose();
        let dsd_dp = -(v.transpose() * proj) / l;
        let da_dp = u * (-u.transpose() * fs + dsd_dp * fsd) + proj * (f_m / l);
        let da_dv = -(u * u.transpose()) * fsd;
        let mut j = Matrix::<6>::zeros();
        j.fixed_view_mut::<3, 3>(0, 3).fill_with_identity();
        j.fixed_view_mut::<3, 3>(3, 0).copy_from(&da_dp);
        j.fixed_view_mut::<3, 3>(3, 3).copy_from(&da_dv);
        j
    }
}

/// Liftoff guard: s = 0 with ṡ < 0, as (ℓ0² − ℓ²)/(2ℓ0) (the planar
/// [`LiftoffGuard`](crate::model::running::LiftoffGuard)'s value, without a square root).
#[derive(Clone, Copy, Debug)]
pub struct SpatialLiftoffGuard<'a>(pub &'a SpatialStance<'a>);

impl Guard<6> for SpatialLiftoffGuard<'_> {
    fn value(&self, _t: f64, x: &Vector<6>) -> f64 {
        let l0 = self.0.params.leg_length;
        (l0 * l0 - (position(x) - self.0.foot).norm_squared()) / (2.0 * l0)
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::PositiveToNonPositive
    }
}

/// Maximum-compression monitor: ℓ·ṡ = −(p − p_χ)ᵀṗ from positive to non-positive.
#[derive(Clone, Copy, Debug)]
pub struct SpatialMaxCompressionGuard<'a>(pub &'a SpatialStance<'a>);

impl Guard<6> for SpatialMaxCompressionGuard<'_> {
    fn value(&self, _t: f64, x: &Vector<6>) -> f64 {
        -(position(x) - self.0.foot).dot(&velocity(x))
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::PositiveToNonPositive
    }
}

/// Peak-force monitor: dF/dt from positive to non-positive.
#[derive(Clone, Copy, Debug)]
pub struct SpatialPeakForceGuard<'a>(pub &'a SpatialStance<'a>);

impl Guard<6> for SpatialPeakForceGuard<'_> {
    fn value(&self, _t: f64, x: &Vector<6>) -> f64 {
        self.0.force_rate(x)
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::PositiveToNonPositive
    }
}

/// Fall guard: the centre of mass reaches the floor.
#[derive(Clone, Copy, Debug)]
pub struct SpatialFallGuard {
    /// Floor height (m).
    pub floor: f64,
}

impl Guard<6> for SpatialFallGuard {
    fn value(&self, _t: f64, x: &Vector<6>) -> f64 {
        x[2] - self.floor
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::PositiveToNonPositive
    }
}
