//! # quartic_gait
//!
//! The quartic running model of Carvalho, Botto and Martins ("Quartic Oscillator Model with
//! Applications in Locomotion") as a running-gait template: the model family, a hybrid
//! integrator with exactly located events, the apex return map, and the paper's
//! parameterization (§V-A).
//!
//! Layers, each importing only those before it:
//! `math → model → integrate → sim → analysis`; `params` and the binaries sit on top.
//! The model code is pure (no I/O, no allocation); only the ROS layer knows about ROS.
#![warn(missing_docs)]
// One `unsafe` block is allowed, with its reason: the call of the stance loop compiled for
// AVX2 and FMA after checking the CPU has them (`sim::running::advance_stance`).
#![deny(unsafe_code)]

pub mod analysis;
pub mod bag;
pub mod cli;
pub mod config;
pub mod integrate;
pub mod math;
pub mod model;
#[cfg(feature = "ros")]
pub mod node;
pub mod params;
pub mod plot;
pub mod ros;
pub mod rt;
pub mod sim;
pub mod telemetry;
