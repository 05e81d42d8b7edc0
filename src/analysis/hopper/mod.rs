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
//!
//! The files, each importing only those before it: `error` (the failures and the [`Transition`]
//! they name), `period` (one period with its flow Jacobians, saltation matrices and monodromy),
//! `flow` (the hybrid flow without the variational equations: the return map that seeds the
//! shooting, and the references the monodromy is checked against), `eigenvalues` (the Floquet multipliers of the monodromy), `shooting` (the periodic
//! orbit by Newton shooting, and its stability).

mod eigenvalues;
mod error;
mod flow;
mod period;
mod shooting;

pub use self::eigenvalues::eigenvalues_4x4;
pub use self::error::{HopperError, Transition};
pub use self::flow::{flight_jacobian, flow_map, return_map};
pub use self::period::{HOPPER_TOLERANCE, Period, liftoff_state, period};
pub use self::shooting::{
    HopperOrbit, NEWTON_TOLERANCE, contact_force_at_liftoff, default_guess, periodic_orbit,
};
