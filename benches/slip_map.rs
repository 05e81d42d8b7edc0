//! The approximate SLIP apex return map (Geyer et al. 2005, eq. 26): evaluations per second on
//! one core (target ≥ 10 million), against one step of the numerical map.
//!
//! The machine may be shared: besides criterion's wall-clock figures, `on_cpu_rate` times the
//! independent-apex loop for about two seconds by the thread's own CPU time (Linux
//! `/proc/thread-self/schedstat`, updated at scheduler ticks, hence the long run): the rate on
//! one core while this thread runs, printed as `on-CPU: … evaluations/s`.

use criterion::{Criterion, Throughput, criterion_group};
use quartic_gait::analysis::slip::{ApexReturnMap, NumericalSlipMap, StepOutcome};
use quartic_gait::analysis::slip_approx::ApproxSlipMap;
use quartic_gait::integrate::Tolerance;
use quartic_gait::model::slip::SlipParams;
use std::hint::black_box;
use std::time::Instant;

/// Nanoseconds this thread has run on a CPU, if the kernel reports it.
fn thread_cpu_ns() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

fn sum_apexes(map: &ApproxSlipMap, ys: &[f64]) -> f64 {
    let mut acc = 0.0;
    for &y in black_box(ys) {
        if let StepOutcome::Apex(v) = map.next_apex(y) {
            acc += v;
        }
    }
    acc
}

const N: usize = 1024;

fn slip_map(c: &mut Criterion) {
    let p = SlipParams::human(11_000.0, 60.0).expect("params");
    let map = ApproxSlipMap::from_apex(p, 1.0, 5.0).expect("map");
    // Apex heights across the map's domain, from the landing height to 1.2 ℓ0.
    let ys: Vec<f64> = (0..N)
        .map(|i| p.touchdown_height() + 0.35 * (i as f64 + 0.5) / N as f64)
        .collect();
    let mut g = c.benchmark_group("slip_map");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("approximate eq. 26, 1024 independent apexes", |b| {
        b.iter(|| sum_apexes(&map, &ys))
    });
    g.bench_function("approximate eq. 26, 1024 iterated steps", |b| {
        b.iter(|| {
            let mut y = black_box(0.9);
            for _ in 0..N {
                y = match map.next_apex(y) {
                    StepOutcome::Apex(v) => v,
                    StepOutcome::Failed(_) => 0.9,
                };
            }
            y
        })
    });
    let num = NumericalSlipMap::from_apex(p, 1.0, 5.0, Tolerance::DEFAULT).expect("map");
    g.throughput(Throughput::Elements(1));
    g.bench_function("numerical step (DOP853 stance)", |b| {
        b.iter(|| num.step(black_box(0.9)).expect("step"))
    });
    g.finish();
}

/// Evaluations per second of thread CPU time (and of wall time) over about two seconds.
fn on_cpu_rate() {
    let p = SlipParams::human(11_000.0, 60.0).expect("params");
    let map = ApproxSlipMap::from_apex(p, 1.0, 5.0).expect("map");
    let ys: Vec<f64> = (0..N)
        .map(|i| p.touchdown_height() + 0.35 * (i as f64 + 0.5) / N as f64)
        .collect();
    let (Some(c0), t0) = (thread_cpu_ns(), Instant::now()) else {
        println!("on-CPU: /proc/thread-self/schedstat unavailable");
        return;
    };
    let mut rounds: u64 = 0;
    while t0.elapsed().as_secs_f64() < 2.0 {
        for _ in 0..100 {
            black_box(sum_apexes(&map, &ys));
        }
        rounds += 100;
    }
    let wall = t0.elapsed().as_secs_f64();
    let cpu = thread_cpu_ns().map_or(f64::NAN, |c1| (c1 - c0) as f64 * 1e-9);
    let evals = (rounds * N as u64) as f64;
    println!(
        "on-CPU: approximate eq. 26: {:.2} million evaluations/s of thread CPU time \
         ({:.2} million/s wall clock, {:.0} % of a core)",
        evals / cpu * 1e-6,
        evals / wall * 1e-6,
        100.0 * cpu / wall
    );
}

criterion_group!(benches, slip_map);

fn main() {
    benches();
    on_cpu_rate();
    Criterion::default().configure_from_args().final_summary();
}
