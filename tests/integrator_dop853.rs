//! DOP853 against DOPRI5 on the running model: same events, same limit cycle.

use quartic_gait::integrate::{
    self, Advance, DenseIntegrator, DormandPrince54, DormandPrince853, Tolerance,
};
use quartic_gait::math::{Vec2, Vector};
use quartic_gait::model::Guard;
use quartic_gait::model::running::{
    LiftoffGuard, MaxCompressionGuard, PeakForceGuard, RunningParams, Stance, vbla_direction,
};

/// The marathon fixed point found with DOPRI5 at the shooting tolerance (a reference computed
/// by the other Runge–Kutta pair, so a change of DOP853 that moves the orbit shows here).
const DOPRI5_SPEED: f64 = 5.463207164767888;
const DOPRI5_APEX_HEIGHT: f64 = 0.920422967624495;

#[test]
fn marathon_fixed_point_matches_the_dopri5_result() {
    let lc = quartic_gait::analysis::fixed_point(RunningParams::marathon(), None).unwrap();
    assert!(
        (lc.fixed_point[1] - DOPRI5_SPEED).abs() < 1e-9,
        "speed {}",
        lc.fixed_point[1]
    );
    assert!(
        (lc.apex_height - DOPRI5_APEX_HEIGHT).abs() < 1e-9,
        "apex height {}",
        lc.apex_height
    );
}

/// All stance events from a touchdown at (vx, vy) until liftoff, re-initialising after each.
fn stance_events<I: DenseIntegrator<4>>(
    ig: &mut I,
    vx: f64,
    vy: f64,
) -> Vec<(usize, f64, Vector<4>)> {
    let p = RunningParams::marathon();
    let o = vbla_direction(&p, vx, vy);
    let x0 = Vector::<4>::new(0.0, vx, -p.leg_length * o.y, vy);
    let stance = Stance::new(&p, Vec2::new(p.leg_length * o.x, 0.0));
    let (lo, mc, pf) = (
        LiftoffGuard(&stance),
        MaxCompressionGuard(&stance),
        PeakForceGuard(&stance),
    );
    let guards: [&dyn Guard<4>; 3] = [&lo, &mc, &pf];
    ig.init(&stance, 0.0, x0);
    let mut events = Vec::new();
    loop {
        match integrate::advance(ig, &stance, &guards, 1.0, 100_000).unwrap() {
            Advance::Reached | Advance::StepLimit => panic!("no liftoff"),
            Advance::Event(c) => {
                events.push((c.guard, c.t, c.x));
                if c.guard == 0 {
                    return events;
                }
                ig.init(&stance, c.t, c.x);
            }
        }
    }
}

#[test]
fn stance_events_agree_with_dopri5() {
    let mut ig5 = DormandPrince54::<4>::new(Tolerance::DEFAULT);
    let mut ig8 = DormandPrince853::<4>::new(Tolerance::DEFAULT);
    let e5 = stance_events(&mut ig5, 5.463, -1.2);
    let e8 = stance_events(&mut ig8, 5.463, -1.2);
    assert_eq!(e5.len(), e8.len());
    for (a, b) in e5.iter().zip(&e8) {
        assert_eq!(a.0, b.0);
        assert!((a.1 - b.1).abs() < 1e-9, "event times {} vs {}", a.1, b.1);
        assert!((a.2 - b.2).amax() < 1e-9, "states {} vs {}", a.2, b.2);
    }
    // The same events at well under half the steps.
    assert!(2 * ig8.stats().accepted < ig5.stats().accepted);
}

#[test]
fn fused_stance_field_and_events_agree_with_the_plain_ones() {
    // FusedStance (the run-time FMA path) is the same field up to rounding: a few ulps per
    // evaluation, and the same liftoff to 1e-12 s and 1e-11 (state) after a whole stance. On a
    // CPU without FMA `f64::mul_add` is computed in software, with the same (exact) rounding.
    use quartic_gait::model::VectorField;
    use quartic_gait::model::running::FusedStance;
    let p = RunningParams::marathon();
    let (vx, vy) = (5.4, -1.2);
    let o = vbla_direction(&p, vx, vy);
    let x0 = Vector::<4>::new(0.0, vx, -p.leg_length * o.y, vy);
    let plain = Stance::new(&p, Vec2::new(p.leg_length * o.x, 0.0));
    let fused = FusedStance(plain);
    assert!(fused.fused_multiply_add());
    for k in 0..50 {
        let x = x0 + Vector::<4>::new(0.01 * k as f64, 0.02, -0.002 * k as f64, 0.05);
        let (a, b) = (plain.rhs(0.0, &x), fused.rhs(0.0, &x));
        assert!((a - b).norm() <= 1e-13 * a.norm(), "{a} vs {b}");
    }
    let liftoff = LiftoffGuard(&plain);
    let run = |sys: &dyn Fn(&mut DormandPrince853<4>) -> Advance<4>| {
        let mut ig = DormandPrince853::<4>::new(Tolerance::DEFAULT);
        sys(&mut ig)
    };
    let a = run(&|ig| {
        ig.init(&plain, 0.0, x0);
        integrate::advance(ig, &plain, &[&liftoff as &dyn Guard<4>], 1.0, 100_000).unwrap()
    });
    let b = run(&|ig| {
        ig.init(&fused, 0.0, x0);
        integrate::advance(ig, &fused, &[&liftoff as &dyn Guard<4>], 1.0, 100_000).unwrap()
    });
    let (Advance::Event(a), Advance::Event(b)) = (a, b) else {
        panic!("no liftoff: {a:?} {b:?}");
    };
    assert!((a.t - b.t).abs() < 1e-12, "liftoff {} vs {}", a.t, b.t);
    assert!((a.x - b.x).norm() < 1e-11, "{} vs {}", a.x, b.x);
    // The simulator runs the fused copy exactly when the CPU has AVX2 and FMA (or the build
    // fuses everywhere): its liftoff is bit for bit that of the matching field.
    #[cfg(target_arch = "x86_64")]
    let fma =
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma");
    #[cfg(not(target_arch = "x86_64"))]
    let fma = false;
    let mut sim =
        quartic_gait::sim::RunningSim::at_touchdown(p, 0.0, Vec2::new(vx, vy), Tolerance::DEFAULT)
            .unwrap()
            .with_monitors(quartic_gait::sim::StanceMonitors::None);
    let lo = loop {
        let e = sim.next_event(f64::INFINITY).unwrap().expect("event");
        if e.kind == quartic_gait::sim::EventKind::Liftoff {
            break e;
        }
    };
    let expected = if fma || quartic_gait::math::FUSED {
        b
    } else {
        a
    };
    assert_eq!((lo.t, lo.x), (expected.t, expected.x), "fma = {fma}");
}
