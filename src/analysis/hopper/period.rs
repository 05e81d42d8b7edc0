//! One period of the hopper from liftoff, integrated with its variational equations
//! (eqs. 21–22): the flight and ground flow Jacobians, the saltation matrices of the impact and
//! of the liftoff (eqs. 25–26), the monodromy Φ̃ (eq. 23) and the return-map Jacobian (eq. 19).

use super::error::{HopperError, Transition};
use crate::analysis::saltation::{flow_to_guard, saltation_matrix, section_projection};
use crate::integrate::{DormandPrince853, Tolerance};
use crate::math::Matrix;
use crate::model::two_mass_hopper::{HopperState, TwoMassHopper};
use crate::model::{ModelError, VectorField};
use nalgebra::{Matrix2, Vector2};

/// Integration tolerance of the shooting (DOP853).
pub const HOPPER_TOLERANCE: Tolerance = Tolerance {
    rtol: 1e-12,
    atol: 1e-13,
};

/// Most integrator steps per phase (a phase of the paper's orbit takes a few dozen).
pub(super) const MAX_STEPS: usize = 20_000;

/// The embedding of u₀ = (z₁, ż₁) in the state on Σ_G2F: x₀ = (z₁, 0, ż₁, 0).
pub fn liftoff_state(u0: &Vector2<f64>) -> HopperState {
    HopperState::new(u0[0], 0.0, u0[1], 0.0)
}

/// One period from liftoff, with the flow Jacobians and saltation matrices of eq. (23).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Period {
    /// u₀ = (z₁, ż₁) at the start.
    pub u0: Vector2<f64>,
    /// u_e = (z₁, ż₁) at the end of the ground phase (eq. 17).
    pub u_e: Vector2<f64>,
    /// Touchdown time t_F2G (s).
    pub touchdown_time: f64,
    /// x⁻_F2G, the state just before the impact (eq. 16).
    pub touchdown_state: HopperState,
    /// Liftoff time t_G2F: the period (s).
    pub period: f64,
    /// x_G2F, the state at liftoff (eq. 17).
    pub liftoff_state: HopperState,
    /// Φ_F(t_F2G), the flight flow Jacobian (eq. 22).
    pub flight_jacobian: Matrix<4>,
    /// S_F2G, the impact saltation matrix (eq. 26).
    pub touchdown_saltation: Matrix<4>,
    /// Φ_G(t_G2F), the ground flow Jacobian (eq. 22, from t_F2G).
    pub ground_jacobian: Matrix<4>,
    /// S_G2F, the liftoff saltation matrix (eq. 25).
    pub liftoff_saltation: Matrix<4>,
    /// Φ̃(t_G2F) = S_G2F Φ_G S_F2G Φ_F, the monodromy (eq. 23).
    pub monodromy: Matrix<4>,
    /// ∂u_e/∂u₀ (eq. 19): Φ̃ projected on the section λ = 0, rows and columns (z₁, ż₁).
    pub return_map_jacobian: Matrix2<f64>,
}

/// Integrates one period from u₀ with the variational equations (eqs. 21–23).
pub fn period(p: &TwoMassHopper, u0: &Vector2<f64>) -> Result<Period, HopperError> {
    let p = p.validated()?;
    if !(u0[0].is_finite() && u0[1].is_finite()) {
        return Err(ModelError::InvalidState("u₀ must be finite").into());
    }
    let x0 = liftoff_state(u0);
    let (flight, ground) = (p.flight(), p.ground());
    let foot_acceleration = flight.rhs(0.0, &x0)[3];
    if foot_acceleration <= 0.0 {
        return Err(HopperError::NotHopping {
            z1: u0[0],
            z1_dot: u0[1],
            foot_acceleration,
        });
    }
    let mut ig = DormandPrince853::<20>::new(HOPPER_TOLERANCE);
    let td = p.touchdown();
    let (t1, x_minus, phi_f) =
        flow_to_guard::<4, 20, _, _, _>(&mut ig, &flight, &td, 0.0, &x0, MAX_STEPS)
            .map_err(|e| HopperError::from_saltation(e, Transition::Touchdown, u0))?;
    let x_plus = p.impact(&x_minus);
    let s_f2g = saltation_matrix(
        &p.impact_jacobian(),
        &flight.rhs(t1, &x_minus),
        &ground.rhs(t1, &x_plus),
        &td.gradient(),
    )
    .map_err(|e| HopperError::from_saltation(e, Transition::Touchdown, u0))?;
    let lo = p.liftoff();
    let (t2, x_lo, phi_g) =
        flow_to_guard::<4, 20, _, _, _>(&mut ig, &ground, &lo, t1, &x_plus, MAX_STEPS)
            .map_err(|e| HopperError::from_saltation(e, Transition::Liftoff, u0))?;
    let f_g = ground.rhs(t2, &x_lo);
    let s_g2f = saltation_matrix(
        &Matrix::<4>::identity(),
        &f_g,
        &flight.rhs(t2, &x_lo),
        &lo.gradient(),
    )
    .map_err(|e| HopperError::from_saltation(e, Transition::Liftoff, u0))?;
    let ground_part = phi_g * s_f2g * phi_f;
    let monodromy = s_g2f * ground_part;
    // The section map: perturbations at fixed time moved along f_G onto λ = 0.
    let on_section = section_projection(&f_g, &lo.gradient())
        .map_err(|e| HopperError::from_saltation(e, Transition::Liftoff, u0))?
        * ground_part;
    let return_map_jacobian = Matrix2::new(
        on_section[(0, 0)],
        on_section[(0, 2)],
        on_section[(2, 0)],
        on_section[(2, 2)],
    );
    Ok(Period {
        u0: *u0,
        u_e: Vector2::new(x_lo[0], x_lo[2]),
        touchdown_time: t1,
        touchdown_state: x_minus,
        period: t2,
        liftoff_state: x_lo,
        flight_jacobian: phi_f,
        touchdown_saltation: s_f2g,
        ground_jacobian: phi_g,
        liftoff_saltation: s_g2f,
        monodromy,
        return_map_jacobian,
    })
}
