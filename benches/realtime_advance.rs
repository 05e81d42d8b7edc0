//! Real-time mode: the time of one 1 ms advance (model only), as percentiles over 200,000 ticks
//! (≈ 580 strides). Run with `cargo bench --bench realtime_advance`.

#[path = "../tests/common/mod.rs"]
mod common;
use quartic_gait::sim::EventBuffer;
use std::time::Instant;

fn main() {
    let mut sim = common::marathon_sim();
    let mut events = EventBuffer::<16>::default();
    let n = 200_000usize;
    let mut ns = Vec::with_capacity(n);
    for k in 1..=n {
        events.clear();
        let t0 = Instant::now();
        sim.advance_to(k as f64 * 1e-3, &mut events)
            .expect("advance");
        let s = std::hint::black_box(sim.sample());
        ns.push(t0.elapsed().as_nanos() as u64);
        std::hint::black_box(s);
    }
    ns.sort_unstable();
    let q = |p: f64| ns[((n as f64 - 1.0) * p) as usize] as f64 / 1e3;
    println!(
        "1 ms advance + sample: p50 {:.2} µs, p90 {:.2} µs, p99 {:.2} µs, p99.9 {:.2} µs, max {:.2} µs ({} ticks)",
        q(0.5),
        q(0.9),
        q(0.99),
        q(0.999),
        ns[n - 1] as f64 / 1e3,
        n
    );
}
