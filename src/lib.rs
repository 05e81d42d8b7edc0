//! # quartic_gait
//!
//! The quartic running model of Carvalho, Botto and Martins ("Quartic Oscillator Model with
//! Applications in Locomotion") as a real-time running-gait template: a point mass on a
//! massless leg whose force is a linear spring plus a quartic, velocity-proportional energy
//! regulation term, f = [m·ω·ε·(s⁴/δ² − s²)·ṡ + m·ω²·s]·û (eq. (15)), with the leg placed in
//! flight along the VBLA direction (1 − μ)·ṗ − μ·g·ŷ (eq. (13)). The library integrates it
//! with exactly located events, analyses its limit cycles, designs it from gait numbers (§V-A),
//! and runs it in real time; the `quartic_gait` CLI and the `quartic_gait_node` ROS 2 node are
//! thin layers over it.
//!
//! # Modules
//!
//! Each module imports only those before it in the chain
//! `math → model → integrate → sim → analysis → rt → telemetry → node, bag`; `ros` (pure
//! interface types) and `params` import nothing of the crate, `config` only `model` and
//! `params`, `plot` only `model` and `analysis`, `security` only `params`; `cli` sits on top, and nothing imports `cli`
//! or `node` (ARCHITECTURE.md has the details).
//!
//! - [`math`]: fixed-size vector aliases and Brent root finding.
//! - [`model`]: the models as pure code (vector fields, guards, resets): oscillators, hop in
//!   place, the running model, SLIP, the two-mass hopper, closed forms, the §V-A design.
//! - [`integrate`]: Dormand–Prince 8(5,3) and 5(4) with dense output; guard location.
//! - [`sim`]: the hybrid simulators (offline event to event, real-time exact-`dt`).
//! - [`analysis`]: the apex return map, Newton shooting, Floquet multipliers, speed regulation,
//!   stability maps, perturbation experiments, the SLIP and hopper analyses, figure data.
//! - [`rt`]: the real-time loop: [`rt::RtCore`] (no thread, no clock), its thread, clocks,
//!   command checks, robot feedback and the lock-free hand-offs.
//! - [`telemetry`]: the one path from the loop to the wire: topic table, stamping, conversion
//!   to messages, `/diagnostics`, the drain and its sinks; measured odometry inbound.
//! - [`ros`]: ROS 2 interface types without middleware: message structs, CDR, QoS, `.msg`
//!   parsing, REP-2011 type hashes.
//! - [`node`] (feature `ros`): the ROS 2 node on ros2-client: parameters, lifecycle, threads.
//! - `security` (feature `security`): SROS2 keystores in `ros2 security`'s layout and the
//!   enclave check the node runs before DDS.
//! - [`bag`]: rosbag2 (MCAP) writing and the offline recording of the node's topics.
//! - [`params`]: ROS 2 parameter files, `-p` overrides, `--ros-args` and remapping.
//! - [`config`]: the running-model parameters read from parameter sources.
//! - [`plot`]: figures (PNG, SVG) and heat maps.
//! - [`cli`]: the `quartic_gait` command line, one file per subcommand.
//!
//! The model code is pure (no I/O, no allocation in the stride loops); only `node` knows
//! about DDS.
#![warn(missing_docs)]
// One `unsafe` block is allowed, with its reason: the call of the stance loop compiled for
// AVX2 and FMA after checking the CPU has them (`sim::stance_dispatch::advance_stance`).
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
#[cfg(feature = "security")]
pub mod security;
pub mod sim;
pub mod telemetry;
