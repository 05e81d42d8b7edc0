//! The quartic running model in three dimensions, with a steering input.
//!
//! The same point mass on a massless leg as in the plane (eqs. 13–15), now with x forward, y
//! left, z up (REP-103): ballistic flight; the leg placed along the VBLA vector 𝒪 of eq. (13),
//! leaned sideways by the steering offset φ ([`LegPlacement`]); touchdown when that foot
//! point reaches the floor while descending; stance about the fixed foot with the leg force of
//! eq. (15) along the leg; liftoff at s = 0, ṡ < 0; apex at ż = 0 in flight.
//!
//! State x = (x, y, z, ẋ, ẏ, ż). The force law ([`leg_force`](super::leg_force)) and the VBLA
//! law ([`vbla_orientation`]) exist once, for both models: the planar model is this one in the
//! vertical plane through the velocity with φ = 0 (`tests/spatial_model.rs` pins that to 1e-9
//! at any heading). The planar code stays, for its speed, where no lateral motion can happen.

mod flight;
mod placement;
mod stance;

pub use flight::{Ballistic3, foot_point};
pub use placement::{LegPlacement, angle_of_attack, heading, leaned, vbla_orientation};
pub use stance::{
    SpatialFallGuard, SpatialLeg, SpatialLiftoffGuard, SpatialMaxCompressionGuard,
    SpatialPeakForceGuard, SpatialStance, position, state, velocity,
};
