//! The Rust examples run in CI: each is included here and its numbers are checked, so an
//! example that stops compiling or starts printing something else fails the tests.

#[allow(dead_code)]
#[path = "../examples/design_and_run.rs"]
mod design_and_run;

use quartic_gait::sim::EventKind;

#[test]
fn design_and_run_designs_finds_the_cycle_and_runs_it_in_real_time() {
    let r = design_and_run::run().expect("the example runs");
    // 1. Table II of the quartic paper.
    assert!((r.design.stiffness - 9824.0).abs() < 10.0);
    assert!((r.design.amplitude - 0.1219).abs() < 1e-4);
    assert!((r.design.vbla_mu - 0.493).abs() < 1e-3);
    // 2. Table III / Fig. 8: the limit cycle, stable.
    let c = &r.cycle;
    assert!(c.residual < 1e-10);
    assert!((c.fixed_point[1] - 5.461).abs() < 0.005 * 5.461);
    assert!((c.metrics.period - 0.346).abs() < 0.005 * 0.346);
    assert!(r.max_modulus < 1.0);
    assert!((r.multipliers[0] - 0.962).abs() < 1e-3 && (r.multipliers[1] + 0.426).abs() < 1e-3);
    // 3. Three strides in ticks of exactly 1 ms, the events at their located times, every
    //    apex at the cycle's speed.
    assert_eq!(r.off_grid_ticks, 0);
    let kinds: Vec<EventKind> = r.events.iter().map(|e| e.0).collect();
    let stride = [EventKind::Touchdown, EventKind::Liftoff, EventKind::Apex];
    assert_eq!(kinds, [stride, stride, stride].concat());
    let apexes: Vec<_> = r.events.iter().filter(|e| e.0 == EventKind::Apex).collect();
    for (n, a) in apexes.iter().enumerate() {
        let t_expected = (n + 1) as f64 * c.metrics.period;
        assert!((a.1 - t_expected).abs() < 1e-6, "apex {n} at {} s", a.1);
        assert!(
            (a.2 - c.fixed_point[1]).abs() < 1e-6,
            "apex {n} speed {}",
            a.2
        );
    }
    assert!((r.peak_tick_force - c.metrics.peak_force).abs() < 0.01 * c.metrics.peak_force);
}
