//! The periodic hopping orbit: a start from the iterated return map, Newton shooting on
//! F(u₀) = u_e(u₀) − u₀ (eq. 18) with J from the variational equations, and the orbit's
//! stability, μ of M = J + I (eqs. 20, 29) and ν of Φ̃ (eq. 30).

use super::eigenvalues::eigenvalues_4x4;
use super::error::HopperError;
use super::flow::return_map;
use super::period::{Period, period};
use crate::analysis::floquet::{Multiplier, eigenvalues_2x2};
use crate::model::two_mass_hopper::TwoMassHopper;
use nalgebra::{Matrix2, Vector2};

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
    fn paper_orbit_is_found() -> Result<(), HopperError> {
        let o = periodic_orbit(&TwoMassHopper::PAPER, None)?;
        assert!(o.residual <= NEWTON_TOLERANCE);
        assert!(o.is_stable());
        Ok(())
    }
}
