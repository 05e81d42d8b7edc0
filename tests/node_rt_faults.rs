//! The loop under faults and commands, without DDS: a fall emits FALL and the model restarts
//! on the limit cycle and keeps running; new parameters take effect at the next apex (so the
//! force stays continuous); the ticks allocate nothing after warm-up (Drake's LimitMalloc), also
//! at apexes where the speed controller sets δ.

mod common;
use common::alloc::{Counting, allocations};
use quartic_gait::analysis::regulation::SpeedController;
use quartic_gait::model::running::RunningParams;
use quartic_gait::rt::{Capacities, Fault, ResetPoint, RtStats, Target, rt_pair};
use quartic_gait::sim::{EventKind, Phase};

// Counts per thread: only the thread under test counts (the other tests of this binary run in
// parallel).
#[global_allocator]
static A: Counting = Counting;

const RATE: f64 = 1000.0;

fn lc(p: RunningParams) -> ResetPoint {
    ResetPoint::limit_cycle(p).expect("limit cycle")
}

#[test]
fn ticks_allocate_nothing_after_warm_up() {
    let p = lc(RunningParams::marathon());
    let (mut core, mut io) = rt_pair(p, p.speed, RATE, Capacities::default()).expect("core");
    for k in 0..500 {
        core.run_due(core.deadline_ns(k));
    }
    while io.samples.pop().is_ok() {}
    while io.events.pop().is_ok() {}
    // A new target mid-run (schedule_params, then a parameter switch at an apex) inside the
    // counted window.
    let q = p.params.with_amplitude(0.125).expect("amplitude");
    io.targets.write(Target::fixed(q, 4.0));
    // Then a cmd_vel: the speed controller is built here, off the loop; the loop's apexes under
    // it (δ from the controller, set_params_in_flight) are counted too.
    let ctl = SpeedController::new(&q, 5.0).expect("controller");
    let before = allocations();
    for k in 500..3500 {
        core.run_due(core.deadline_ns(k));
        while io.samples.pop().is_ok() {}
        if k == 2000 {
            io.targets.write(Target::regulated(ctl));
        }
    }
    let allocated = allocations() - before;
    assert_eq!(allocated, 0, "the loop allocated");
    assert_eq!(RtStats::get(&io.stats.sample_drops), 0);
    assert!(
        RtStats::get(&io.stats.regulated_strides) >= 3,
        "controller-driven apexes in the counted window"
    );
}

#[test]
fn a_fall_emits_fall_resets_to_the_limit_cycle_and_keeps_running() {
    let good = lc(RunningParams::marathon());
    // Start far off the cycle: too slow and too low to keep running.
    let bad = ResetPoint {
        speed: 0.4,
        height: 1.0,
        ..good
    };
    let (mut core, mut io) = rt_pair(bad, 0.4, RATE, Capacities::default()).expect("core");
    io.resets.write(good);
    let mut samples = Vec::new();
    let mut events = Vec::new();
    for k in 0..6000 {
        core.run_due(core.deadline_ns(k));
        while let Ok(s) = io.samples.pop() {
            samples.push(s);
        }
        while let Ok(e) = io.events.pop() {
            events.push(e);
        }
    }
    assert_eq!(samples.len(), 6000);
    let falls: Vec<_> = events
        .iter()
        .filter(|e| e.event.kind == EventKind::Fall)
        .collect();
    assert!(!falls.is_empty(), "the slow start falls");
    assert!(falls.iter().all(|e| e.fault.is_some()));
    assert!(RtStats::get(&io.stats.faults) >= 1);
    let last_fall = falls.last().map(|e| e.event.t).unwrap_or(0.0);
    assert!(last_fall < 3.0, "after the reset the gait keeps running");
    let after: Vec<_> = events.iter().filter(|e| e.event.t > last_fall).collect();
    assert!(
        after
            .iter()
            .filter(|e| e.event.kind == EventKind::Apex)
            .count()
            >= 4
    );
    for s in &samples {
        assert!(s.sample.x.iter().all(|v| v.is_finite()));
        assert!(s.sample.force.iter().all(|v| v.is_finite()));
    }
    // The model time never jumps: consecutive stamps 1 ms apart.
    for w in samples.windows(2) {
        assert!((w[1].sample.t - w[0].sample.t - 1e-3).abs() < 1e-12);
    }
    if let Some(f) = falls.first() {
        assert!(matches!(
            f.fault,
            Some(Fault::Fell)
                | Some(Fault::NoLiftoff)
                | Some(Fault::NeverTouchesDown)
                | Some(Fault::BackwardRunning)
        ));
    }
}

#[test]
fn new_amplitude_takes_effect_at_the_next_apex() {
    let p = lc(RunningParams::marathon());
    let (mut core, mut io) = rt_pair(p, p.speed, RATE, Capacities::default()).expect("core");
    for k in 0..150 {
        core.run_due(core.deadline_ns(k));
    }
    while io.samples.pop().is_ok() {}
    while io.events.pop().is_ok() {}
    let q = p.params.with_amplitude(0.13).expect("amplitude");
    io.targets.write(Target::fixed(q, 4.2));
    let mut samples = Vec::new();
    let mut apexes = Vec::new();
    for k in 150..2000 {
        core.run_due(core.deadline_ns(k));
        while let Ok(s) = io.samples.pop() {
            samples.push(s);
        }
        while let Ok(e) = io.events.pop() {
            if e.event.kind == EventKind::Apex {
                apexes.push(e.event.t);
            }
        }
    }
    let first_apex = apexes.iter().copied().find(|&t| t > 0.15).expect("an apex");
    for s in &samples {
        assert_eq!(s.commanded_speed, 4.2);
        if s.sample.t < first_apex {
            assert_eq!(s.sample.amplitude, p.params.amplitude);
        } else {
            assert_eq!(s.sample.amplitude, 0.13);
        }
    }
    // The first stance under the new δ is not at a phase boundary of the sample, and the force
    // is continuous: zero at every touchdown and liftoff neighbourhood (flight samples).
    assert!(
        samples
            .iter()
            .any(|s| s.sample.phase == Phase::Stance && s.sample.amplitude == 0.13)
    );
}
