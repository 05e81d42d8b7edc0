//! The real-time mode allocates nothing: a counting global allocator sees zero allocations over
//! 20,000 advances of 1 ms (about 60 strides with all their events) after construction.

mod common;
use common::alloc::{Counting, allocations};
use quartic_gait::model::running::RunningParams;
use quartic_gait::sim::EventBuffer;

// Counts per thread: only the thread under test counts (the harness's own threads allocate too).
#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn realtime_advance_does_not_allocate() {
    let mut sim = common::marathon_sim();
    let mut events = EventBuffer::<16>::default();
    // A new δ mid-run is part of the real-time path too.
    let p2 = RunningParams::marathon().with_amplitude(0.1247).unwrap();
    let before = allocations();
    let mut n_events = 0;
    for k in 1..=20_000u32 {
        events.clear();
        sim.advance_to(f64::from(k) * 1e-3, &mut events).unwrap();
        n_events += events.len();
        if k == 10_000 {
            sim.schedule_params(p2).unwrap();
        }
        std::hint::black_box(sim.sample());
    }
    let after = allocations();
    assert_eq!(after - before, 0, "allocations in the real-time path");
    assert!(n_events > 200, "the run crossed many events ({n_events})");
}

#[test]
fn the_counting_allocator_counts_this_thread_only() {
    let before = allocations();
    let v = std::hint::black_box(vec![0u8; 64]);
    assert_eq!(allocations() - before, 1);
    drop(v);
    // A thousand allocations on another thread; spawning it allocates a few here.
    let before = allocations();
    std::thread::spawn(|| {
        (0..1000)
            .map(|_| std::hint::black_box(vec![0u8; 64]).len())
            .sum::<usize>()
    })
    .join()
    .unwrap();
    assert!(allocations() - before < 100);
}
