//! The real-time mode allocates nothing: a counting global allocator sees zero allocations over
//! 20,000 advances of 1 ms (about 60 strides with all their events) after construction.

use quartic_gait::integrate::Tolerance;
use quartic_gait::model::running::RunningParams;
use quartic_gait::sim::{EventBuffer, RunningSim};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
thread_local! {
    // Only the thread under test counts (the harness's own threads allocate too).
    static COUNTING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

// SAFETY: forwards to the system allocator and only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn realtime_advance_does_not_allocate() {
    let mut sim = RunningSim::at_apex(
        RunningParams::marathon(),
        0.0,
        5.46,
        0.92,
        Tolerance::DEFAULT,
    )
    .unwrap();
    let mut events = EventBuffer::<16>::default();
    // A new δ mid-run is part of the real-time path too.
    let p2 = RunningParams::marathon().with_amplitude(0.1247).unwrap();
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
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
    COUNTING.with(|c| c.set(false));
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "allocations in the real-time path");
    assert!(n_events > 200, "the run crossed many events ({n_events})");
}
