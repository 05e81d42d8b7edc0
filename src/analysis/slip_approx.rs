//! The approximate stance solution of Geyer, Seyfarth & Blickhan (2005), its apex return map
//! (eq. 26) and the special case a = 0 (§4.3).
//!
//! The code lives beside the numerical map in [`crate::analysis::slip`] (files `approx.rs`
//! and `a0.rs`), which shares its step vocabulary ([`StepOutcome`](super::slip::StepOutcome),
//! [`SlipError`](super::slip::SlipError)) and compares the two; this module is its public
//! path.

pub use super::slip::a0::{
    A0FixedPoint, a0_apex_height, a0_fixed_point, a0_min_energy, a0_min_stiffness, a0_stiffness,
    a0_swept_angle,
};
pub use super::slip::approx::{ApproxSlipMap, ApproxStance};
