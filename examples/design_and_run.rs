//! From gait numbers to a real-time template, in three library calls:
//!
//! 1. design the running model from the marathon gait's numbers (§V-A of the quartic paper:
//!    speed, mass, leg length, contact time, duty factor → k, δ, μ);
//! 2. find its limit cycle (Newton shooting on the apex map) and the cycle's Floquet
//!    multipliers (variational equations and saltation matrices);
//! 3. run it in the real-time mode for three strides: the node's loop state ([`RtCore`]) driven
//!    by hand, one 1 ms tick after another, with no thread and no clock.
//!
//! ```sh
//! cargo run --release --example design_and_run
//! ```
//!
//! `tests/docs_examples.rs` includes this file and checks the numbers it prints.

use quartic_gait::analysis::fixed_point;
use quartic_gait::analysis::floquet::apex_stability;
use quartic_gait::analysis::{LimitCycle, SHOOTING_TOLERANCE};
use quartic_gait::model::parameterization::{Design, GaitSpec};
use quartic_gait::model::running::RunningParams;
use quartic_gait::rt::{Capacities, ResetPoint, RtCore, rt_pair};
use quartic_gait::sim::EventKind;

/// What the three steps found.
pub struct Report {
    /// The design of step 1.
    pub design: Design,
    /// The model parameters designed (ε = 5 m⁻²).
    pub params: RunningParams,
    /// The limit cycle of step 2.
    pub cycle: LimitCycle,
    /// Its Floquet multipliers (real parts, largest modulus first) and the largest modulus.
    pub multipliers: [f64; 2],
    /// The largest multiplier modulus.
    pub max_modulus: f64,
    /// Ticks run in step 3.
    pub ticks: u64,
    /// (event kind, exact time (s), forward speed (m/s)) of every event the loop reported.
    pub events: Vec<(EventKind, f64, f64)>,
    /// The largest leg force over the ticks (N).
    pub peak_tick_force: f64,
    /// Ticks whose stamp was not k / rate_hz exactly.
    pub off_grid_ticks: u64,
}

/// The three steps, without printing.
pub fn run() -> Result<Report, Box<dyn std::error::Error>> {
    // 1. Gait numbers → model parameters (Table II of the quartic paper).
    let spec = GaitSpec {
        speed: 5.55,
        mass: 55.17,
        leg_length: 1.0,
        contact_time: 0.170,
        duty_factor: 0.25,
        gravity: 9.81,
    };
    let design = spec.design()?;
    let params = design.running_params(&spec, 5.0)?;

    // 2. The limit cycle and its multipliers.
    let cycle = fixed_point(params, None)?;
    let stability = apex_stability(
        &params,
        cycle.fixed_point[1],
        cycle.apex_height,
        SHOOTING_TOLERANCE,
    )?;
    let [l1, l2] = stability.multipliers;

    // 3. Real time: the loop starts at the limit cycle's apex and ticks at 1 kHz. A driver
    //    (the node's loop thread, or this loop) calls `run_due` with the clock's time; each
    //    tick advances the model exactly to k / rate_hz and hands a sample over, and events
    //    arrive with their located times.
    let start = ResetPoint::limit_cycle(params)?;
    let rate_hz = 1000.0;
    let (mut core, mut io): (RtCore, _) =
        rt_pair(start, start.speed, rate_hz, Capacities::default())?;
    let strides = 3.0;
    // Ticks 0, 1, … up to the first at or after the third apex.
    let ticks = (strides * cycle.metrics.period * rate_hz).ceil() as u64 + 1;
    let mut events = Vec::new();
    let mut peak_tick_force: f64 = 0.0;
    let mut off_grid_ticks = 0;
    for k in 0..ticks {
        core.run_due(core.deadline_ns(k));
        while let Ok(tick) = io.samples.pop() {
            if tick.sample.t != tick.k as f64 / rate_hz {
                off_grid_ticks += 1;
            }
            peak_tick_force = peak_tick_force.max(tick.sample.force.norm());
        }
        while let Ok(e) = io.events.pop() {
            events.push((e.event.kind, e.event.t, e.event.x[3]));
        }
    }

    Ok(Report {
        design,
        params,
        cycle,
        multipliers: [l1.re, l2.re],
        max_modulus: l1.modulus(),
        ticks: core.next_tick(),
        events,
        peak_tick_force,
        off_grid_ticks,
    })
}

#[allow(dead_code)] // a test includes this file for `run`
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let r = run()?;
    let (d, p, c) = (&r.design, &r.params, &r.cycle);
    println!(
        "1. design (quartic paper §V-A, Table II): 5.55 m/s, 55.17 kg, ℓ0 = 1 m, t_c = 170 ms, DF = 0.25"
    );
    println!(
        "   k = {:.1} N/m, ω = {:.3} rad/s, α = {:.4} m, δ = {:.4} m, μ = {:.3}, f_max = {:.0} N, Δℓ = {:.3} m",
        d.stiffness, d.omega, d.alpha, d.amplitude, d.vbla_mu, d.f_max, d.max_compression
    );
    println!(
        "   model: m = {} kg, ℓ0 = {} m, k = {:.1} N/m, ε = {} 1/m², δ = {:.4} m, μ = {:.3}",
        p.mass, p.leg_length, p.stiffness, p.energy_regulation, p.amplitude, p.vbla_mu
    );
    let m = &c.metrics;
    println!(
        "2. limit cycle: apex speed {:.4} m/s, apex height {:.4} m, T* = {:.1} ms, t_c = {:.1} ms, f_max = {:.1} N (‖F‖ = {:.0e})",
        c.fixed_point[1],
        c.apex_height,
        m.period * 1e3,
        m.contact_time * 1e3,
        m.peak_force,
        c.residual
    );
    println!(
        "   Floquet multipliers {:.4}, {:.4}: largest modulus {:.4} < 1, a stable gait",
        r.multipliers[0], r.multipliers[1], r.max_modulus
    );
    println!(
        "3. real time: {} ticks of 1 ms ({} off the k/rate grid), peak leg force {:.1} N",
        r.ticks, r.off_grid_ticks, r.peak_tick_force
    );
    for (kind, t, speed) in &r.events {
        println!("   {:>8.4} s  {kind:?}  ẋ = {speed:.4} m/s", t);
    }
    Ok(())
}
