//! Shared helpers for the integration tests.
//!
//! Shared helpers for the integration tests and the benchmarks (which include this file with
//! `#[path = "../tests/common/mod.rs"] mod common;`).
//!
//! Each binary compiles all of this but uses only part of it, hence the module-wide
//! `dead_code` allowance. `alloc`: the counting allocator; `cli`: running the `quartic_gait`
//! binary; `peers`: the Python peers. Here: tolerances ([`rel`], [`assert_rel`],
//! [`assert_near`]), the marathon start state ([`MARATHON_APEX`], [`marathon_sim`]) and
//! Table I's model ([`table1`]).
#![allow(dead_code)]

pub mod alloc;
pub mod cli;
pub mod peers;

use std::path::PathBuf;

use quartic_gait::integrate::Tolerance;
use quartic_gait::model::running::RunningParams;
use quartic_gait::sim::RunningSim;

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

/// Asserts |got − expected| ≤ tol (an absolute tolerance), printing both values.
#[track_caller]
pub fn assert_near(what: &str, got: f64, expected: f64, tol: f64) {
    eprintln!("{what}: got {got:.3}, expected {expected}");
    assert!(
        (got - expected).abs() <= tol,
        "{what}: got {got}, expected {expected}, |Δ| > {tol}"
    );
}

/// The marathon start state (apex speed ẋ in m/s, apex height y in m): near the limit cycle of
/// [`RunningParams::marathon`] (5.4632, 0.9204), and the initial guess for finding it.
pub const MARATHON_APEX: (f64, f64) = (5.46, 0.92);

/// The marathon model started at [`MARATHON_APEX`] at t = 0, at [`Tolerance::DEFAULT`].
pub fn marathon_sim() -> RunningSim {
    let (speed, height) = MARATHON_APEX;
    RunningSim::at_apex(
        RunningParams::marathon(),
        0.0,
        speed,
        height,
        Tolerance::DEFAULT,
    )
    .expect("the marathon start state")
}

/// Table I's model with ω = 6π s⁻¹ (α = g/ω² ≈ 0.02761 m; the printed α = 0.03 m does not
/// reproduce the printed results).
pub fn table1(epsilon: f64) -> RunningParams {
    let w = 6.0 * std::f64::consts::PI;
    RunningParams::new(50.0, 1.0, 50.0 * w * w, epsilon, 0.1, 0.5, 9.81).unwrap()
}
