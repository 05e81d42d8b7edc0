//! DOP853 against DOPRI5 on the running model: same events, same limit cycle.

use quartic_gait::integrate::{
    self, Advance, DenseIntegrator, DormandPrince54, DormandPrince853, Tolerance,
};
use quartic_gait::math::{Vec2, Vector};
use quartic_gait::model::Guard;
use quartic_gait::model::running::{
    LiftoffGuard, MaxCompressionGuard, PeakForceGuard, RunningParams, Stance, vbla_direction,
};

/// The marathon fixed point found with DOPRI5 (commit 3fa4d4a, shooting tolerance).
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
