//! Real-time mode: the time of one 1 ms advance (model only), as percentiles over 200,000 ticks
//! (≈ 580 strides), for the planar simulator and for the 3-D one the node runs (straight, and
//! turning at a steering offset of 0.2 rad), interleaved in one run. Run with
//! `cargo bench --bench realtime_advance`.

#[path = "../tests/common/mod.rs"]
mod common;
use quartic_gait::integrate::Tolerance;
use quartic_gait::math::Vec3;
use quartic_gait::model::running::RunningParams;
use quartic_gait::model::running::spatial::LegPlacement;
use quartic_gait::sim::{EventBuffer, SpatialEvent, SpatialSim};
use std::time::Instant;

const TICKS: usize = 200_000;

fn report(what: &str, mut ns: Vec<u64>) {
    ns.sort_unstable();
    let n = ns.len();
    let q = |p: f64| ns[((n as f64 - 1.0) * p) as usize] as f64 / 1e3;
    println!(
        "{what}: 1 ms advance + sample: p50 {:.2} µs, p90 {:.2} µs, p99 {:.2} µs, p99.9 {:.2} µs, max {:.2} µs ({n} ticks)",
        q(0.5),
        q(0.9),
        q(0.99),
        q(0.999),
        ns[n - 1] as f64 / 1e3,
    );
}

/// Times `tick(t_k)` for t_k = k ms, k = 1..=TICKS (ns each).
fn time_ticks(mut tick: impl FnMut(f64)) -> Vec<u64> {
    let mut ns = Vec::with_capacity(TICKS);
    for k in 1..=TICKS {
        let t0 = Instant::now();
        tick(k as f64 * 1e-3);
        ns.push(t0.elapsed().as_nanos() as u64);
    }
    ns
}

fn planar() -> Vec<u64> {
    let mut sim = common::marathon_sim();
    let mut events = EventBuffer::<16>::default();
    time_ticks(|t| {
        events.clear();
        sim.advance_to(t, &mut events).expect("advance");
        std::hint::black_box(sim.sample());
    })
}

fn spatial(steering: f64) -> Vec<u64> {
    let lc = quartic_gait::analysis::fixed_point(RunningParams::marathon(), None).expect("cycle");
    let mut sim = SpatialSim::at_apex(
        RunningParams::marathon(),
        LegPlacement::Vbla { steering },
        0.0,
        Vec3::new(0.0, 0.0, lc.apex_height),
        Vec3::new(lc.fixed_point[1], 0.0, 0.0),
        Tolerance::DEFAULT,
    )
    .expect("sim");
    let mut events = EventBuffer::<16, SpatialEvent>::default();
    time_ticks(|t| {
        events.clear();
        sim.advance_to(t, &mut events).expect("advance");
        std::hint::black_box(sim.sample());
    })
}

fn main() {
    for round in 0..2 {
        println!("round {}", round + 1);
        report("planar RunningSim", planar());
        report("3-D SpatialSim, straight", spatial(0.0));
        report("3-D SpatialSim, steering 0.2 rad", spatial(0.2));
    }
}
