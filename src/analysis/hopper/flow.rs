//! The hybrid flow of the hopper without the variational equations: the return map u₀ ↦ u_e
//! (eq. 17) that seeds the shooting, and the references the monodromy is checked against, the
//! discontinuous solution φ(x₀, t) (eq. 24, for finite differences) and the flight flow
//! Jacobian over a fixed time (for the flow a little past liftoff).

use super::error::{HopperError, Transition};
use super::period::{HOPPER_TOLERANCE, MAX_STEPS, liftoff_state};
use crate::analysis::saltation::flow_to_guard;
use crate::integrate::{self, Advance, DenseIntegrator, DormandPrince853};
use crate::math::Matrix;
use crate::model::two_mass_hopper::{HopperState, TwoMassHopper};
use crate::model::{CrossingDirection, FnGuard};
use nalgebra::Vector2;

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
