//! The quartic running model in the plane, eqs. (13)–(15) of the quartic paper.
//!
//! A point mass on a massless leg. In flight the body is ballistic and the leg is placed by the
//! VBLA rule, eq. (13); touchdown is the VBLA foot point reaching the floor while descending
//! (ẏ < 0), which fixes the contact point (reset: p_χ ← p + ℓ0·𝒪/‖𝒪‖, state continuous). In stance
//! the leg force is eq. (15); liftoff is s = 0 with ṡ < 0 (reset: the flight arc starts from the
//! state); the apex is ẏ = 0 in flight.
//!
//! State x = (x, ẋ, y, ẏ) in the world, y up (the ROS z axis). The paper's X measures x and y from
//! the centre of mass at the last touchdown (§V); the simulator in [`crate::sim`] keeps both forms.
//!
//! [`spatial`] is the same model in three dimensions (REP-103 axes), with a steering input to the
//! leg placement; the plane here is its special case with no lateral motion.

mod flight;
mod params;
pub mod spatial;
mod stance;

pub use flight::{
    Ballistic, FlightFailure, descent_root, touchdown_angle, touchdown_guard, vbla_direction,
    vbla_foot_point,
};
pub use params::{PARAMETER_NAMES, RunningParams};
pub use stance::{
    FallGuard, FusedStance, LegKinematics, LiftoffGuard, MaxCompressionGuard, PeakForceGuard,
    Stance, leg_damping, leg_force,
};
