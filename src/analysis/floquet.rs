//! Floquet multipliers of the running model's apex return map P: (ẋ, h) → (ẋ', h'), from the
//! variational equations along the stride and the saltation matrices of its events (Zelei &
//! Insperger, eqs. 22–26), composed as in eq. (23).
//!
//! The stride apex → touchdown → liftoff → apex: ballistic flight (Φ in closed form); touchdown
//! saltation with the foot-placement reset (the stance is written about the foot, q = p − p_χ,
//! p_χ = p + ℓ0·𝒪̂ of eq. 13, so the reset carries the Jacobian of the VBLA direction); stance
//! with Φ̇ = f_x Φ; liftoff saltation (no reset); flight; projection on the apex section ẏ = 0.

use super::AnalysisError;
use super::saltation::{SaltationError, flow_to_guard, saltation_matrix, section_projection};
use crate::integrate::{DormandPrince853, Tolerance};
use crate::math::{Matrix, Vec2, Vector};
use crate::model::VectorField;
use crate::model::running::{Ballistic, LiftoffGuard, RunningParams, Stance};
use crate::sim::SimError;
use nalgebra::{Matrix2, SMatrix};

/// A Floquet multiplier (an eigenvalue of the return-map Jacobian), possibly complex.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Multiplier {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Multiplier {
    /// |λ|.
    pub fn modulus(&self) -> f64 {
        self.re.hypot(self.im)
    }
}

/// Linear stability of the apex map at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApexStability {
    /// DP, the 2 × 2 Jacobian of the apex map on (ẋ, apex height).
    pub jacobian: Matrix2<f64>,
    /// Its eigenvalues, largest modulus first.
    pub multipliers: [Multiplier; 2],
}

/// The eigenvalues of a 2 × 2 matrix, largest modulus first.
pub fn eigenvalues_2x2(m: &Matrix2<f64>) -> [Multiplier; 2] {
    let tr = m.trace();
    let det = m.determinant();
    let disc = 0.25 * tr * tr - det;
    let mut ev = if disc >= 0.0 {
        let r = disc.sqrt();
        [
            Multiplier {
                re: 0.5 * tr + r,
                im: 0.0,
            },
            Multiplier {
                re: 0.5 * tr - r,
                im: 0.0,
            },
        ]
    } else {
        let i = (-disc).sqrt();
        [
            Multiplier {
                re: 0.5 * tr,
                im: i,
            },
            Multiplier {
                re: 0.5 * tr,
                im: -i,
            },
        ]
    };
    if ev[1].modulus() > ev[0].modulus() {
        ev.swap(0, 1);
    }
    ev
}

fn flight_field(x: &Vector<4>, g: f64) -> Vector<4> {
    Vector::<4>::new(x[1], 0.0, x[3], -g)
}

fn flight_jacobian(tau: f64) -> Matrix<4> {
    let mut j = Matrix::<4>::identity();
    j[(0, 1)] = tau;
    j[(2, 3)] = tau;
    j
}

/// ∂𝒪̂/∂v of the VBLA direction (eq. 13): (1 − μ)(I − 𝒪̂𝒪̂ᵀ)/‖𝒪‖.
fn vbla_direction_jacobian(p: &RunningParams, v: Vec2) -> (Vec2, Matrix2<f64>) {
    let o = Vec2::new(
        (1.0 - p.vbla_mu) * v.x,
        (1.0 - p.vbla_mu) * v.y - p.vbla_mu * p.gravity,
    );
    let n = o.norm();
    let u = o / n;
    (
        u,
        (Matrix2::identity() - u * u.transpose()) * ((1.0 - p.vbla_mu) / n),
    )
}

fn salt(e: SaltationError) -> AnalysisError {
    match e {
        SaltationError::Integrate(i) => AnalysisError::Sim(SimError::Integrate(i)),
        other => AnalysisError::Saltation(other),
    }
}

/// The apex-map Jacobian DP at the apex (ẋ = `speed`, height `height` above the floor) by the
/// variational equations and saltation matrices, and its Floquet multipliers.
pub fn apex_stability(
    params: &RunningParams,
    speed: f64,
    height: f64,
    tol: Tolerance,
) -> Result<ApexStability, AnalysisError> {
    let p = params.validated().map_err(SimError::from)?;
    let (g, l0) = (p.gravity, p.leg_length);
    let x_apex = Vector::<4>::new(0.0, speed, height, 0.0);
    // Flight to touchdown.
    let arc = Ballistic {
        t0: 0.0,
        x0: x_apex,
        gravity: g,
    };
    let t_td = arc
        .touchdown_time(&p, 0.0)
        .map_err(|_| SimError::NeverTouchesDown {
            t: 0.0,
            foot_height: f64::NAN,
        })?;
    let x_td = arc.state_at(t_td);
    let phi_f1 = flight_jacobian(t_td);
    // Touchdown: guard h = y + ℓ0·𝒪̂_y(v) (floor 0); reset to stance coordinates
    // q = (−ℓ0·𝒪̂_x(v), y), velocities unchanged.
    let (u, du) = vbla_direction_jacobian(&p, Vec2::new(x_td[1], x_td[3]));
    let h_td = SMatrix::<f64, 1, 4>::new(0.0, l0 * du[(1, 0)], 1.0, l0 * du[(1, 1)]);
    let mut r_td = Matrix::<4>::identity();
    r_td[(0, 0)] = 0.0;
    r_td[(0, 1)] = -l0 * du[(0, 0)];
    r_td[(0, 3)] = -l0 * du[(0, 1)];
    let q0 = Vector::<4>::new(-l0 * u.x, x_td[1], x_td[2], x_td[3]);
    let stance = Stance::new(&p, Vec2::zeros());
    let s_td = saltation_matrix(
        &r_td,
        &flight_field(&x_td, g),
        &stance.rhs(t_td, &q0),
        &h_td,
    )
    .map_err(salt)?;
    // Stance with the variational equation, to liftoff.
    let mut ig = DormandPrince853::<20>::new(tol);
    let (t_lo, q_lo, phi_s) = flow_to_guard::<4, 20, _, _, _>(
        &mut ig,
        &stance,
        &LiftoffGuard(&stance),
        t_td,
        &q0,
        100_000,
    )
    .map_err(salt)?;
    // Liftoff: guard h = s = ℓ0 − ‖q‖, no reset (back to world coordinates by a translation).
    let ql = Vec2::new(q_lo[0], q_lo[2]);
    let uq = ql / ql.norm();
    let h_lo = SMatrix::<f64, 1, 4>::new(-uq.x, 0.0, -uq.y, 0.0);
    let s_lo = saltation_matrix(
        &Matrix::<4>::identity(),
        &stance.rhs(t_lo, &q_lo),
        &flight_field(&q_lo, g),
        &h_lo,
    )
    .map_err(salt)?;
    // Flight to the apex and the section ẏ = 0.
    if q_lo[3] <= 0.0 {
        return Err(SimError::NeverTouchesDown {
            t: t_lo,
            foot_height: f64::NAN,
        }
        .into());
    }
    let tau = q_lo[3] / g;
    let phi_f2 = flight_jacobian(tau);
    let x_a = Ballistic {
        t0: 0.0,
        x0: q_lo,
        gravity: g,
    }
    .state_at(tau);
    let s_a = section_projection(
        &flight_field(&x_a, g),
        &SMatrix::<f64, 1, 4>::new(0.0, 0.0, 0.0, 1.0),
    )
    .map_err(salt)?;
    let phi = s_a * phi_f2 * s_lo * phi_s * s_td * phi_f1;
    // Restrict to z = (ẋ, y): components 1 and 2.
    let jacobian = Matrix2::new(phi[(1, 1)], phi[(1, 2)], phi[(2, 1)], phi[(2, 2)]);
    Ok(ApexStability {
        jacobian,
        multipliers: eigenvalues_2x2(&jacobian),
    })
}
