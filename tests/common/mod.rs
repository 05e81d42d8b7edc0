//! Shared helpers for the integration tests.
//!
//! Each test binary compiles all of this but uses only part of it, hence the module-wide
//! `dead_code` allowance. `cli`: running the `quartic_gait` binary; `peers`: the Python peers.
#![allow(dead_code)]

pub mod cli;
pub mod peers;

use std::path::PathBuf;

use quartic_gait::model::running::RunningParams;

/// The package root (`CARGO_MANIFEST_DIR`).
pub fn manifest_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Relative difference |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Asserts |a − b| ≤ tol·|b| with a readable message.
#[track_caller]
pub fn assert_rel(what: &str, got: f64, paper: f64, tol: f64) {
    assert!(
        rel(got, paper) <= tol,
        "{what}: got {got}, paper {paper}, relative error {:.3e} > {tol:e}",
        rel(got, paper)
    );
}

/// Table I's model with ω = 6π s⁻¹ (α = g/ω² ≈ 0.02761 m; the printed α = 0.03 m does not
/// reproduce the printed results).
pub fn table1(epsilon: f64) -> RunningParams {
    let w = 6.0 * std::f64::consts::PI;
    RunningParams::new(50.0, 1.0, 50.0 * w * w, epsilon, 0.1, 0.5, 9.81).unwrap()
}
