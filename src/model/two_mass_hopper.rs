//! The two-mass vertical hopper with inelastic ground–foot impact of Zelei & Insperger
//! ("Simplest mechanical model of stable hopping with inelastic ground-foot impact").
//!
//! Two particles on a vertical line: the upper one m₁ = μm (the body) and the lower one
//! m₂ = (1 − μ)m (the foot), joined by an active spring–damper of stiffness k and rest length
//! L₀ whose damping is d_F > 0 in flight and d_G < 0 (energy injection) on the ground.
//! State x = (z₁, z₂, ż₁, ż₂), heights measured **upward** from the ground, gravity −g.
//!
//! Sign convention: the paper's eqs. (3)–(6) print the accelerations as
//! `g + k/m₁(z₁ − z₂ − L₀) + …`, i.e. with the opposite sign of the physics for z up; with z up
//! and gravity −g (this module) the paper's contact force (eq. 9), its guards (eqs. 7–8) and its
//! numbers (eqs. 27–30) reproduce. Flight (eq. 3, z up):
//!
//! m₁ z̈₁ = −m₁g − k(z₁ − z₂ − L₀) − d_F(ż₁ − ż₂),   m₂ z̈₂ = −m₂g + k(z₁ − z₂ − L₀) + d_F(ż₁ − ż₂);
//!
//! ground (eq. 4, foot held at z₂ = ż₂ = 0): m₁ z̈₁ = −m₁g − k(z₁ − L₀) − d_G ż₁, z̈₂ = 0.

use super::{CrossingDirection, Guard, Linearization, ModelError, VectorField, check};
use crate::math::{Matrix, Vector};
use nalgebra::SMatrix;

/// The hopper's state (z₁, z₂, ż₁, ż₂) (m, m, m/s, m/s).
pub type HopperState = Vector<4>;

/// A row gradient ∂h/∂x of a scalar guard on the state.
pub type Gradient = SMatrix<f64, 1, 4>;

/// Physical parameters of the hopper (§2.1, §4.1).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct TwoMassHopper {
    /// Gravity g (m/s²).
    pub gravity: f64,
    /// Total mass m = m₁ + m₂ (kg).
    pub mass: f64,
    /// Mass ratio μ = m₁/m ∈ (0, 1): the share of the upper particle (§2.1).
    pub mass_ratio: f64,
    /// Spring stiffness k (N/m).
    pub stiffness: f64,
    /// Flight-phase damping d_F (N·s/m).
    pub damping_flight: f64,
    /// Ground-phase damping d_G (N·s/m; negative: the actuator injects energy).
    pub damping_ground: f64,
    /// Rest length L₀ of the spring (m).
    pub leg_length: f64,
}

impl Default for TwoMassHopper {
    fn default() -> Self {
        Self::PAPER
    }
}

impl TwoMassHopper {
    /// The paper's numerical example (§4.1): g = 9.81, m = 75, μ = 0.8, k = 15000, d_F = 150,
    /// d_G = −80, L₀ = 1.
    pub const PAPER: Self = Self {
        gravity: 9.81,
        mass: 75.0,
        mass_ratio: 0.8,
        stiffness: 15000.0,
        damping_flight: 150.0,
        damping_ground: -80.0,
        leg_length: 1.0,
    };

    /// The parameters, checked: g, m, k, L₀ > 0, μ ∈ (0, 1), dampings finite.
    pub fn validated(&self) -> Result<Self, ModelError> {
        check("gravity", self.gravity, self.gravity > 0.0, "g > 0")?;
        check("mass", self.mass, self.mass > 0.0, "m > 0")?;
        check(
            "mass_ratio",
            self.mass_ratio,
            self.mass_ratio > 0.0 && self.mass_ratio < 1.0,
            "0 < μ < 1",
        )?;
        check("stiffness", self.stiffness, self.stiffness > 0.0, "k > 0")?;
        check(
            "damping_flight",
            self.damping_flight,
            true,
            "a finite number",
        )?;
        check(
            "damping_ground",
            self.damping_ground,
            true,
            "a finite number",
        )?;
        check(
            "leg_length",
            self.leg_length,
            self.leg_length > 0.0,
            "L₀ > 0",
        )?;
        Ok(*self)
    }

    /// Upper mass m₁ = μm (kg).
    pub fn upper_mass(&self) -> f64 {
        self.mass_ratio * self.mass
    }

    /// Lower (foot) mass m₂ = (1 − μ)m (kg).
    pub fn lower_mass(&self) -> f64 {
        (1.0 - self.mass_ratio) * self.mass
    }

    /// α = √(k/m) (1/s; eqs. 5–6).
    pub fn alpha(&self) -> f64 {
        (self.stiffness / self.mass).sqrt()
    }

    /// Damping ratios (D_F, D_G) = d/(2αm) (eqs. 5–6).
    pub fn damping_ratios(&self) -> (f64, f64) {
        let s = 2.0 * self.alpha() * self.mass;
        (self.damping_flight / s, self.damping_ground / s)
    }

    /// The flight-phase vector field f_F (eq. 3).
    pub fn flight(&self) -> Flight<'_> {
        Flight(self)
    }

    /// The ground-phase vector field f_G (eq. 4).
    pub fn ground(&self) -> Ground<'_> {
        Ground(self)
    }

    /// The ground contact force on m₂, λ = −m₂g − k(L₀ − z₁ + z₂) + d_G(ż₁ − ż₂) (eq. 9);
    /// negative pushes, positive pulls.
    pub fn contact_force(&self, x: &HopperState) -> f64 {
        -self.lower_mass() * self.gravity - self.stiffness * (self.leg_length - x[0] + x[1])
            + self.damping_ground * (x[2] - x[3])
    }

    /// ∂λ/∂x = (k, −k, d_G, −d_G) (gradient of eqs. 8–9).
    pub fn contact_force_gradient(&self) -> Gradient {
        Gradient::new(
            self.stiffness,
            -self.stiffness,
            self.damping_ground,
            -self.damping_ground,
        )
    }

    /// The height of m₁ at which λ = 0 for a given ż₁ with the foot on the ground: the
    /// liftoff line of eq. (9), z₁ = L₀ + (m₂g − d_G ż₁)/k.
    pub fn liftoff_height(&self, z1_dot: f64) -> f64 {
        self.leg_length
            + (self.lower_mass() * self.gravity - self.damping_ground * z1_dot) / self.stiffness
    }

    /// The touchdown guard h_F2G = z₂, firing from positive to non-positive (eq. 7).
    pub fn touchdown(&self) -> Touchdown {
        Touchdown
    }

    /// The liftoff guard h_G2F = λ, firing from negative to non-negative (eq. 8).
    pub fn liftoff(&self) -> Liftoff<'_> {
        Liftoff(self)
    }

    /// The inelastic impact of the foot, g_F2G(x) = (z₁, z₂, ż₁, 0) (eq. 12).
    pub fn impact(&self, x: &HopperState) -> HopperState {
        HopperState::new(x[0], x[1], x[2], 0.0)
    }

    /// ∂g_F2G/∂x = diag(1, 1, 1, 0) (Jacobian of eq. 12, the projection P_a of eq. 14).
    pub fn impact_jacobian(&self) -> Matrix<4> {
        Matrix::<4>::from_diagonal(&Vector::<4>::new(1.0, 1.0, 1.0, 0.0))
    }

    /// Total mechanical energy (kinetic + gravitational + spring) (J; Fig. 4).
    pub fn energy(&self, x: &HopperState) -> f64 {
        let (m1, m2) = (self.upper_mass(), self.lower_mass());
        let s = x[0] - x[1] - self.leg_length;
        0.5 * m1 * x[2] * x[2]
            + 0.5 * m2 * x[3] * x[3]
            + self.gravity * (m1 * x[0] + m2 * x[1])
            + 0.5 * self.stiffness * s * s
    }
}

/// The flight-phase field f_F of eq. (3) (z up, gravity −g).
#[derive(Clone, Copy, Debug)]
pub struct Flight<'a>(&'a TwoMassHopper);

impl VectorField<4> for Flight<'_> {
    fn rhs(&self, _t: f64, x: &HopperState) -> HopperState {
        let p = self.0;
        let force = p.stiffness * (x[0] - x[1] - p.leg_length) + p.damping_flight * (x[2] - x[3]);
        HopperState::new(
            x[2],
            x[3],
            -p.gravity - force / p.upper_mass(),
            -p.gravity + force / p.lower_mass(),
        )
    }
}

impl Linearization<4> for Flight<'_> {
    fn dfdx(&self, _t: f64, _x: &HopperState) -> Matrix<4> {
        let p = self.0;
        let (a1, b1) = (
            p.stiffness / p.upper_mass(),
            p.damping_flight / p.upper_mass(),
        );
        let (a2, b2) = (
            p.stiffness / p.lower_mass(),
            p.damping_flight / p.lower_mass(),
        );
        Matrix::<4>::new(
            0.0, 0.0, 1.0, 0.0, //
            0.0, 0.0, 0.0, 1.0, //
            -a1, a1, -b1, b1, //
            a2, -a2, b2, -b2,
        )
    }
}

/// The ground-phase field f_G of eq. (4): the foot is held (ż₂ = 0, z̈₂ = 0) and m₁ moves on
/// the spring with the negative damping d_G.
#[derive(Clone, Copy, Debug)]
pub struct Ground<'a>(&'a TwoMassHopper);

impl VectorField<4> for Ground<'_> {
    fn rhs(&self, _t: f64, x: &HopperState) -> HopperState {
        let p = self.0;
        let force = p.stiffness * (x[0] - p.leg_length) + p.damping_ground * x[2];
        HopperState::new(x[2], 0.0, -p.gravity - force / p.upper_mass(), 0.0)
    }
}

impl Linearization<4> for Ground<'_> {
    fn dfdx(&self, _t: f64, _x: &HopperState) -> Matrix<4> {
        let p = self.0;
        let mut j = Matrix::<4>::zeros();
        j[(0, 2)] = 1.0;
        j[(2, 0)] = -p.stiffness / p.upper_mass();
        j[(2, 2)] = -p.damping_ground / p.upper_mass();
        j
    }
}

/// Touchdown of the foot: h_F2G = z₂ from positive to non-positive (eq. 7).
#[derive(Clone, Copy, Debug, Default)]
pub struct Touchdown;

impl Touchdown {
    /// ∂h_F2G/∂x = (0, 1, 0, 0).
    pub fn gradient(&self) -> Gradient {
        Gradient::new(0.0, 1.0, 0.0, 0.0)
    }
}

impl Guard<4> for Touchdown {
    fn value(&self, _t: f64, x: &HopperState) -> f64 {
        x[1]
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::PositiveToNonPositive
    }
}

/// Liftoff: the contact force λ (eq. 9) from negative (pushing) to non-negative (eq. 8).
#[derive(Clone, Copy, Debug)]
pub struct Liftoff<'a>(&'a TwoMassHopper);

impl Liftoff<'_> {
    /// ∂h_G2F/∂x = ∂λ/∂x.
    pub fn gradient(&self) -> Gradient {
        self.0.contact_force_gradient()
    }
}

impl Guard<4> for Liftoff<'_> {
    fn value(&self, _t: f64, x: &HopperState) -> f64 {
        self.0.contact_force(x)
    }
    fn direction(&self) -> CrossingDirection {
        CrossingDirection::NegativeToNonNegative
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::saltation::jacobian_fd;

    #[test]
    fn derived_parameters_match_section_4_1() {
        let p = TwoMassHopper::PAPER;
        assert!((p.upper_mass() - 60.0).abs() < 1e-12);
        assert!((p.lower_mass() - 15.0).abs() < 1e-12);
        assert!((p.alpha() - 14.14).abs() < 5e-3);
        let (df, dg) = p.damping_ratios();
        assert!((df - 0.0707).abs() < 5e-5);
        assert!((dg + 0.0377).abs() < 5e-5);
    }

    #[test]
    fn jacobians_match_finite_differences() {
        let p = TwoMassHopper::PAPER;
        let x = HopperState::new(1.02, 0.1, 1.3, -0.4);
        let fd = |f: &dyn VectorField<4>| {
            jacobian_fd(|y: &HopperState| Ok::<_, ()>(f.rhs(0.0, y)), &x, 1e-6).unwrap_or_default()
        };
        assert!((p.flight().dfdx(0.0, &x) - fd(&p.flight())).norm() < 1e-5);
        assert!((p.ground().dfdx(0.0, &x) - fd(&p.ground())).norm() < 1e-5);
        let lam = jacobian_fd(
            |y: &HopperState| Ok::<_, ()>(nalgebra::SVector::<f64, 1>::new(p.contact_force(y))),
            &x,
            1e-6,
        )
        .unwrap_or_default();
        assert!((p.contact_force_gradient() - lam).norm() < 1e-5);
    }

    #[test]
    fn flight_and_ground_agree_on_m1_when_the_foot_is_down_at_zero_damping_difference() {
        // With z₂ = ż₂ = 0 and d_F = d_G the two fields give m₁ the same acceleration.
        let p = TwoMassHopper {
            damping_flight: -80.0,
            ..TwoMassHopper::PAPER
        };
        let x = HopperState::new(1.01, 0.0, 0.7, 0.0);
        assert!((p.flight().rhs(0.0, &x)[2] - p.ground().rhs(0.0, &x)[2]).abs() < 1e-12);
        // and m₂'s free acceleration equals λ/m₂ (the force the ground stops supplying).
        let a2 = p.flight().rhs(0.0, &x)[3];
        assert!((a2 - p.contact_force(&x) / p.lower_mass()).abs() < 1e-9);
    }

    #[test]
    fn bad_parameters_are_named() {
        for (p, name) in [
            (
                TwoMassHopper {
                    mass: 0.0,
                    ..TwoMassHopper::PAPER
                },
                "mass",
            ),
            (
                TwoMassHopper {
                    mass_ratio: 1.0,
                    ..TwoMassHopper::PAPER
                },
                "mass_ratio",
            ),
            (
                TwoMassHopper {
                    damping_ground: f64::NAN,
                    ..TwoMassHopper::PAPER
                },
                "damping_ground",
            ),
        ] {
            match p.validated() {
                Err(ModelError::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
                other => panic!("{name}: {other:?}"),
            }
        }
    }
}
