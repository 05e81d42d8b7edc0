//! Offline throughput: strides (apex to apex) per second for the marathon model at the test
//! tolerance, and the marathon fixed point by Newton shooting.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use quartic_gait::analysis::floquet::apex_stability;
use quartic_gait::analysis::{SHOOTING_TOLERANCE, fixed_point};
use quartic_gait::integrate::Tolerance;
use quartic_gait::model::running::RunningParams;
use quartic_gait::sim::{RunningSim, StanceMonitors};

#[path = "../tests/common/mod.rs"]
mod common;
use common::MARATHON_APEX;

fn strides(c: &mut Criterion) {
    let p = RunningParams::marathon();
    let lc = fixed_point(p, None).expect("marathon limit cycle");
    let mut g = c.benchmark_group("marathon");
    g.throughput(Throughput::Elements(100));
    // The apex return map (touchdown, liftoff, apex) and the full event set (also maximum
    // compression and peak force): the same trajectory, at the same tolerance.
    for (name, monitors) in [
        (
            "100 strides, Tolerance::DEFAULT, apex map",
            StanceMonitors::None,
        ),
        (
            "100 strides, Tolerance::DEFAULT, all stance events",
            StanceMonitors::All,
        ),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut sim = RunningSim::at_apex(
                    p,
                    0.0,
                    lc.fixed_point[1],
                    lc.apex_height,
                    Tolerance::DEFAULT,
                )
                .expect("start")
                .with_monitors(monitors);
                for _ in 0..100 {
                    sim.next_apex(&mut ()).expect("stride");
                }
                sim.t()
            })
        });
    }
    g.throughput(Throughput::Elements(1));
    g.bench_function("fixed point (Newton shooting)", |b| {
        b.iter(|| fixed_point(p, Some(MARATHON_APEX)).expect("fixed point"))
    });
    g.bench_function("fixed point + Floquet multipliers (variational)", |b| {
        b.iter(|| {
            let lc = fixed_point(p, Some(MARATHON_APEX)).expect("fixed point");
            apex_stability(&p, lc.fixed_point[1], lc.apex_height, SHOOTING_TOLERANCE)
                .expect("stability")
        })
    });
    g.finish();
}

criterion_group!(benches, strides);
criterion_main!(benches);
