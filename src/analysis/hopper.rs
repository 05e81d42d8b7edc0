//! Periodic hopping of the two-mass hopper (Zelei & Insperger, §3): Newton shooting on
//! u₀ = (z₁, ż₁) at liftoff (eqs. 15–18), the return-map Jacobian M = J + I (eqs. 19–20), and the
//! monodromy matrix Φ̃(t_G2F) = S_G2F Φ_G S_F2G Φ_F (eq. 23) built from the general
//! variational/saltation mechanism of [`super::saltation`] (eqs. 21–22, 25–26).
//!
//! A period starts on Σ_G2F (liftoff, z₂ = ż₂ = 0, so only u₀ is free), flies under f_F until the
//! foot touches down (h_F2G = z₂ = 0), jumps by the impact g_F2G (ż₂ → 0), and stays on the
//! ground under f_G until the contact force λ vanishes (h_G2F = λ = 0); u_e = (z₁, ż₁) there.
//! M is the Jacobian of u₀ ↦ u_e, i.e. the monodromy projected on the section λ = 0 and
//! restricted to (z₁, ż₁). The monodromy's multipliers are ν = (1, μ₁, 0, 0): 1 along the flow,
//! the two zeros from the impact, which removes the foot's (z₂, ż₂) perturbations (eq. 30).

use super::floquet::{Multiplier, REAL_PAIR_TOLERANCE, eigenvalues_2x2};
use super::saltation::{SaltationError, flow_to_guard, saltation_matrix, section_projection};
use crate::integrate::{
    self, Advance, DenseIntegrator, DormandPrince853, IntegrateError, Tolerance,
};
use crate::math::Matrix;
use crate::model::two_mass_hopper::{HopperState, TwoMassHopper};
use crate::model::{CrossingDirection, FnGuard, ModelError, VectorField};
use nalgebra::{Matrix2, Vector2};

/// Which phase transition an error refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Transition {
    /// Flight to ground: the foot's impact (Σ_F2G, eq. 7).
    Touchdown,
    /// Ground to flight: the contact force vanishes (Σ_G2F, eq. 8).
    Liftoff,
}

impl std::fmt::Display for Transition {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Transition::Touchdown => "touchdown (F2G, z₂ = 0)",
            Transition::Liftoff => "liftoff (G2F, λ = 0)",
        })
    }
}

/// Failures of the hopper analysis, naming what went wrong.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum HopperError {
    /// A parameter is out of range (named).
    #[error(transparent)]
    InvalidParameter(#[from] ModelError),
    /// Newton shooting did not converge: no periodic orbit near the start.
    #[error(
        "no periodic orbit: Newton shooting did not converge after {iterations} iterations (‖F‖ = {residual:e})"
    )]
    NoPeriodicOrbit {
        /// Iterations run.
        iterations: usize,
        /// Last ‖u_e − u₀‖.
        residual: f64,
    },
    /// The Newton Jacobian J = M − I is singular (a multiplier of M is 1).
    #[error(
        "singular Newton step at z₁ = {z1} m, ż₁ = {z1_dot} m/s (J = M − I is singular: a multiplier of M is 1)"
    )]
    SingularNewtonStep {
        /// z₁ of the iterate (m).
        z1: f64,
        /// ż₁ of the iterate (m/s).
        z1_dot: f64,
    },
    /// The flow is tangent to a switching surface: the saltation matrix does not exist.
    #[error(
        "grazing {transition}: the flow is tangent to the switching surface (h_x·f = {rate:e})"
    )]
    Grazing {
        /// Where.
        transition: Transition,
        /// h_x·f⁻.
        rate: f64,
    },
    /// A phase never reached its switching surface.
    #[error(
        "the {transition} does not happen (within the step budget) after starting from z₁ = {z1} m, ż₁ = {z1_dot} m/s"
    )]
    NoTransition {
        /// The missing transition.
        transition: Transition,
        /// z₁ at the period start (m).
        z1: f64,
        /// ż₁ at the period start (m/s).
        z1_dot: f64,
    },
    /// The foot does not leave the ground at the period start (its free acceleration is ≤ 0).
    #[error(
        "no hop from z₁ = {z1} m, ż₁ = {z1_dot} m/s: the foot would accelerate into the ground ({foot_acceleration} m/s²)"
    )]
    NotHopping {
        /// z₁ (m).
        z1: f64,
        /// ż₁ (m/s).
        z1_dot: f64,
        /// z̈₂ under f_F at the start (m/s²).
        foot_acceleration: f64,
    },
    /// The eigenvalue iteration did not converge (non-finite matrix).
    #[error("the eigenvalues of the monodromy matrix could not be computed")]
    Eigenvalues,
    /// Integration failed.
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
    /// Any other failure of the variational machinery.
    #[error(transparent)]
    Saltation(SaltationError),
}

impl HopperError {
    fn from_saltation(e: SaltationError, transition: Transition, u0: &Vector2<f64>) -> Self {
        match e {
            SaltationError::Grazing { rate } => HopperError::Grazing { transition, rate },
            SaltationError::NoCrossing => HopperError::NoTransition {
                transition,
                z1: u0[0],
                z1_dot: u0[1],
            },
            SaltationError::Integrate(i) => HopperError::Integrate(i),
            other => HopperError::Saltation(other),
        }
    }
}

/// Integration tolerance of the shooting (DOP853).
pub const HOPPER_TOLERANCE: Tolerance = Tolerance {
    rtol: 1e-12,
    atol: 1e-13,
};

/// Most integrator steps per phase (a phase of the paper's orbit takes a few dozen).
const MAX_STEPS: usize = 20_000;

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

/// The return map u₀ ↦ u_e(u₀) of eq. (17) without the variational equations.
pub fn return_map(p: &TwoMassHopper, u0: &Vector2<f64>) -> Result<Vector2<f64>, HopperError> {
    let x = flow_map(p, &liftoff_state(u0), f64::INFINITY, 1)?;
    Ok(Vector2::new(x[0], x[2]))
}

/// The hybrid flow from a flight state x₀ at t = 0: flight, impact, ground, and (after liftoff)
/// flight again, until `t_end` or the end of the `periods`-th ground phase, whichever is first.
/// This is the discontinuous solution φ(x₀, t) of eq. (24), the finite-difference oracle of Φ̃.
pub fn flow_map(
    p: &TwoMassHopper,
    x0: &HopperState,
    t_end: f64,
    periods: usize,
) -> Result<HopperState, HopperError> {
    let p = p.validated()?;
    let u0 = Vector2::new(x0[0], x0[2]);
    let (flight, ground) = (p.flight(), p.ground());
    let (td, lo) = (p.touchdown(), p.liftoff());
    let mut ig = DormandPrince853::<4>::new(HOPPER_TOLERANCE);
    let (mut t, mut x) = (0.0, *x0);
    let mut grounds = 0;
    loop {
        // Flight.
        ig.init(&flight, t, x);
        match integrate::advance(&mut ig, &flight, &[&td], t_end, MAX_STEPS)? {
            Advance::Reached => return Ok(*ig.x()),
            Advance::StepLimit => {
                return Err(HopperError::NoTransition {
                    transition: Transition::Touchdown,
                    z1: u0[0],
                    z1_dot: u0[1],
                });
            }
            Advance::Event(c) => (t, x) = (c.t, p.impact(&c.x)),
        }
        // Ground.
        ig.init(&ground, t, x);
        match integrate::advance(&mut ig, &ground, &[&lo], t_end, MAX_STEPS)? {
            Advance::Reached => return Ok(*ig.x()),
            Advance::StepLimit => {
                return Err(HopperError::NoTransition {
                    transition: Transition::Liftoff,
                    z1: u0[0],
                    z1_dot: u0[1],
                });
            }
            Advance::Event(c) => (t, x) = (c.t, c.x),
        }
        grounds += 1;
        if grounds >= periods {
            return Ok(x);
        }
    }
}

/// The flight flow Jacobian Φ_F over `duration` from `x0` (eq. 22), for comparing Φ̃ with the
/// flow a little past liftoff.
pub fn flight_jacobian(
    p: &TwoMassHopper,
    x0: &HopperState,
    duration: f64,
) -> Result<Matrix<4>, HopperError> {
    let p = p.validated()?;
    let clock = FnGuard {
        g: move |t: f64, _x: &HopperState| t - duration,
        direction: CrossingDirection::NegativeToNonNegative,
    };
    let mut ig = DormandPrince853::<20>::new(HOPPER_TOLERANCE);
    let u0 = Vector2::new(x0[0], x0[2]);
    let (_, _, phi) =
        flow_to_guard::<4, 20, _, _, _>(&mut ig, &p.flight(), &clock, 0.0, x0, MAX_STEPS)
            .map_err(|e| HopperError::from_saltation(e, Transition::Touchdown, &u0))?;
    Ok(phi)
}

/// The periodic hopping orbit and its linear stability.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HopperOrbit {
    /// The parameters.
    pub params: TwoMassHopper,
    /// The fixed point u₀* = (z₁, ż₁) at liftoff.
    pub fixed_point: Vector2<f64>,
    /// The period at the fixed point, with its Jacobians.
    pub period: Period,
    /// J = ∂F/∂u₀ of the Newton iteration (eq. 18), from the variational equations.
    pub newton_jacobian: Matrix2<f64>,
    /// M = J + I (eq. 20).
    pub return_map_jacobian: Matrix2<f64>,
    /// Eigenvalues μᵢ of M, largest modulus first (eq. 29).
    pub multipliers: [Multiplier; 2],
    /// Eigenvalues νᵢ of Φ̃(t_G2F), the Floquet multipliers, largest modulus first (eq. 30).
    pub monodromy_multipliers: [Multiplier; 4],
    /// ‖u_e − u₀‖ at the fixed point.
    pub residual: f64,
    /// Newton iterations used.
    pub newton_iterations: usize,
}

impl HopperOrbit {
    /// Whether all |μᵢ| < 1 (§3.2).
    pub fn is_stable(&self) -> bool {
        self.multipliers.iter().all(|m| m.modulus() < 1.0)
    }
}

/// The eigenvalues of a 4 × 4 matrix, largest modulus first (real Schur form).
pub fn eigenvalues_4x4(m: &Matrix<4>) -> Result<[Multiplier; 4], HopperError> {
    if !m.iter().all(|v| v.is_finite()) {
        return Err(HopperError::Eigenvalues);
    }
    let schur = nalgebra::linalg::Schur::try_new(*m, f64::EPSILON, 10_000)
        .ok_or(HopperError::Eigenvalues)?;
    let ev = schur.complex_eigenvalues();
    // A pair whose imaginary parts are at roundoff level is a real (e.g. the double zero of the
    // monodromy, eq. 23, which the Schur form may split into ±1e-15·i).
    let split = REAL_PAIR_TOLERANCE * m.norm().max(1.0);
    let mut out = [Multiplier { re: 0.0, im: 0.0 }; 4];
    for (o, e) in out.iter_mut().zip(ev.iter()) {
        let im = if e.im.abs() <= split { 0.0 } else { e.im };
        *o = Multiplier { re: e.re, im };
    }
    out.sort_by(|a, b| b.modulus().total_cmp(&a.modulus()));
    Ok(out)
}

/// Newton residual tolerance on ‖u_e − u₀‖ (m and m/s).
pub const NEWTON_TOLERANCE: f64 = 1e-11;

/// Most Newton iterations.
const MAX_NEWTON: usize = 40;

/// Most return-map iterations of [`default_guess`].
const GUESS_ITERATIONS: usize = 100;

/// A start for the shooting: from ż₁ = √(g L₀) on the liftoff line λ = 0, iterate the return
/// map (contracting near a stable orbit) until it settles, for at most 100 periods; if a period
/// fails (the hop grows without bound, the body settles on the ground) the last state reached is
/// returned and the shooting reports what fails.
pub fn default_guess(p: &TwoMassHopper) -> Result<Vector2<f64>, HopperError> {
    let p = p.validated()?;
    let v = (p.gravity * p.leg_length).sqrt();
    let mut u = Vector2::new(p.liftoff_height(v), v);
    for _ in 0..GUESS_ITERATIONS {
        let Ok(next) = return_map(&p, &u) else { break };
        let step = (next - u).norm();
        u = next;
        if step <= 1e-6 * (1.0 + u.norm()) {
            break;
        }
    }
    Ok(u)
}

/// Finds the periodic orbit by Newton shooting on F(u₀) = u_e(u₀) − u₀ (eq. 18), J from the
/// variational equations, and its stability: M = J + I (eq. 20) and Φ̃ (eq. 23).
/// `guess` defaults to [`default_guess`].
pub fn periodic_orbit(
    p: &TwoMassHopper,
    guess: Option<Vector2<f64>>,
) -> Result<HopperOrbit, HopperError> {
    let p = p.validated()?;
    let mut u = match guess {
        Some(g) => g,
        None => default_guess(&p)?,
    };
    let mut per = period(&p, &u)?;
    let mut f = per.u_e - u;
    let mut iterations = 0;
    while f.norm() > NEWTON_TOLERANCE {
        if iterations >= MAX_NEWTON {
            return Err(HopperError::NoPeriodicOrbit {
                iterations,
                residual: f.norm(),
            });
        }
        iterations += 1;
        let j = per.return_map_jacobian - Matrix2::identity();
        let step = j
            .lu()
            .solve(&(-f))
            .filter(|s| s.iter().all(|v| v.is_finite()))
            .ok_or(HopperError::SingularNewtonStep {
                z1: u[0],
                z1_dot: u[1],
            })?;
        // Damped step: halve until the residual decreases (or give up after a few halvings).
        let mut lambda = 1.0;
        let mut accepted = None;
        for _ in 0..8 {
            let trial = u + step * lambda;
            if let Ok(pt) = period(&p, &trial) {
                let ft = pt.u_e - trial;
                if ft.norm() < f.norm() || lambda < 1.0 / 64.0 {
                    accepted = Some((trial, pt, ft));
                    break;
                }
            }
            lambda *= 0.5;
        }
        match accepted {
            Some((ut, pt, ft)) => (u, per, f) = (ut, pt, ft),
            None => {
                return Err(HopperError::NoPeriodicOrbit {
                    iterations,
                    residual: f.norm(),
                });
            }
        }
    }
    let newton_jacobian = per.return_map_jacobian - Matrix2::identity();
    let return_map_jacobian = newton_jacobian + Matrix2::identity();
    Ok(HopperOrbit {
        params: p,
        fixed_point: u,
        period: per,
        newton_jacobian,
        return_map_jacobian,
        multipliers: eigenvalues_2x2(&return_map_jacobian),
        monodromy_multipliers: eigenvalues_4x4(&per.monodromy)?,
        residual: f.norm(),
        newton_iterations: iterations,
    })
}

/// The guard of eq. (8) is satisfied at the fixed point: λ(x_G2F) (for checks).
pub fn contact_force_at_liftoff(orbit: &HopperOrbit) -> f64 {
    orbit.params.contact_force(&orbit.period.liftoff_state)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roundoff_pairs_are_real_and_true_pairs_stay_complex() -> Result<(), HopperError> {
        // diag(1, 0.5) ⊕ a rotation scaled by 1e-16 (roundoff) and by 0.3 (a true pair).
        let mut m = Matrix::<4>::zeros();
        m[(0, 0)] = 1.0;
        m[(1, 1)] = 0.5;
        m[(2, 3)] = 1e-16;
        m[(3, 2)] = -1e-16;
        let ev = eigenvalues_4x4(&m)?;
        assert!(ev.iter().all(|e| e.im == 0.0), "{ev:?}");
        assert_eq!((ev[0].re, ev[1].re), (1.0, 0.5));
        m[(2, 3)] = 0.3;
        m[(3, 2)] = -0.3;
        let ev = eigenvalues_4x4(&m)?;
        assert!(
            (ev[2].im.abs() - 0.3).abs() < 1e-15 && ev[2].im == -ev[3].im,
            "{ev:?}"
        );
        Ok(())
    }

    #[test]
    fn paper_orbit_is_found() -> Result<(), HopperError> {
        let o = periodic_orbit(&TwoMassHopper::PAPER, None)?;
        assert!(o.residual <= NEWTON_TOLERANCE);
        assert!(o.is_stable());
        Ok(())
    }

    #[test]
    fn saltation_failures_name_the_transition() {
        let u = Vector2::new(1.0, 1.0);
        assert_eq!(
            HopperError::from_saltation(
                SaltationError::Grazing { rate: 0.0 },
                Transition::Touchdown,
                &u
            ),
            HopperError::Grazing {
                transition: Transition::Touchdown,
                rate: 0.0
            }
        );
        let e = HopperError::from_saltation(SaltationError::NoCrossing, Transition::Liftoff, &u);
        assert!(matches!(
            e,
            HopperError::NoTransition {
                transition: Transition::Liftoff,
                ..
            }
        ));
        assert!(e.to_string().contains("liftoff"));
    }

    #[test]
    fn eigenvalues_of_a_rotation_are_complex() -> Result<(), HopperError> {
        let mut m = Matrix::<4>::identity() * 0.5;
        m[(0, 1)] = -0.3;
        m[(1, 0)] = 0.3;
        let ev = eigenvalues_4x4(&m)?;
        assert!((ev[0].im.abs() - 0.3).abs() < 1e-12 && (ev[0].re - 0.5).abs() < 1e-12);
        assert!(eigenvalues_4x4(&(m * f64::NAN)).is_err());
        Ok(())
    }
}
