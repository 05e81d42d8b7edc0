//! Physics and invariants of the SLIP: energy conservation and time symmetry of the numerical
//! stance, the touchdown guard against the closed-form flight, and the two maps' fixed points
//! and slopes against each other.

use quartic_gait::analysis::slip::{
    ApexReturnMap, NumericalSlipMap, StanceEnd, StepOutcome, fixed_point,
};
use quartic_gait::analysis::slip_approx::ApproxSlipMap;
use quartic_gait::integrate::{self, Advance, DenseIntegrator, DormandPrince853, Tolerance};
use quartic_gait::math::Vector;
use quartic_gait::model::slip::{SlipParams, SlipTouchdownGuard};
use quartic_gait::model::{Guard, VectorField};
fn params() -> SlipParams {
    SlipParams::human(11_000.0, 60.0).unwrap()
}

fn energy(p: &SlipParams, x: &Vector<4>) -> f64 {
    let l = x[0].hypot(x[2]);
    0.5 * p.mass * (x[1] * x[1] + x[3] * x[3])
        + p.mass * p.gravity * x[2]
        + 0.5 * p.stiffness * (p.leg_length - l).powi(2)
}

#[test]
fn numerical_stance_conserves_energy_and_is_symmetric_at_the_fixed_point() {
    let p = params();
    let map = NumericalSlipMap::from_apex(p, 1.0, 5.0, Tolerance::DEFAULT).unwrap();
    let y = fixed_point(&map, 0.885).unwrap();
    let speed = p.apex_speed(map.energy(), y).unwrap();
    let td = p.touchdown(y, speed).unwrap();
    let x0 = p.stance_start(td.velocity);
    let e0 = energy(&p, &x0);
    let mut worst: f64 = 0.0;
    let s = map
        .stance(&td, 1e-3, &mut |_, x| {
            worst = worst.max((energy(&p, x) / e0 - 1.0).abs())
        })
        .unwrap();
    assert!(worst < 1e-11, "energy drift {worst:e}");
    let StanceEnd::Liftoff(x1) = s.end else {
        panic!("fell")
    };
    // A symmetric contact: the liftoff mirrors the touchdown (x ↦ −x, ẏ ↦ −ẏ), Δφ = 2α0 − π.
    assert!((x1[0] + x0[0]).abs() < 1e-9 && (x1[2] - x0[2]).abs() < 1e-9);
    assert!((x1[1] - x0[1]).abs() < 1e-8 && (x1[3] + x0[3]).abs() < 1e-8);
    assert!((s.swept_angle - (2.0 * p.angle_of_attack - std::f64::consts::PI)).abs() < 1e-9);
    // Apex energy E_s equals the stance energy.
    assert!((e0 / map.energy() - 1.0).abs() < 1e-14);
}

struct Ballistic(f64);
impl VectorField<4> for Ballistic {
    fn rhs(&self, _t: f64, x: &Vector<4>) -> Vector<4> {
        Vector::<4>::new(x[1], 0.0, x[3], -self.0)
    }
}

#[test]
fn touchdown_guard_located_by_the_integrator_matches_the_closed_form_flight() {
    let p = params();
    let td = p.touchdown(1.0, 5.0).unwrap();
    let guard = SlipTouchdownGuard {
        height: p.touchdown_height(),
    };
    let guards: [&dyn Guard<4>; 1] = [&guard];
    let mut ig = DormandPrince853::<4>::new(Tolerance::DEFAULT);
    let sys = Ballistic(p.gravity);
    ig.init(&sys, 0.0, Vector::<4>::new(0.0, 5.0, 1.0, 0.0));
    let Advance::Event(c) = integrate::advance(&mut ig, &sys, &guards, 10.0, 10_000).unwrap()
    else {
        panic!("no touchdown")
    };
    assert!(
        (c.t - td.flight_time).abs() < 1e-12,
        "{} vs {}",
        c.t,
        td.flight_time
    );
    assert!((c.x[3] - td.velocity.y).abs() < 1e-11);
    assert_eq!(ig.t(), c.t);
}

#[test]
fn both_maps_have_a_stable_fixed_point_near_each_other_at_11_kn_per_m() {
    let p = params();
    let num = NumericalSlipMap::from_apex(p, 1.0, 5.0, Tolerance::DEFAULT).unwrap();
    let app = ApproxSlipMap::from_apex(p, 1.0, 5.0).unwrap();
    let slope = |m: &dyn Fn(f64) -> f64, y: f64| (m(y + 1e-6) - m(y - 1e-6)) / 2e-6;
    let step = |m: &dyn ApexReturnMap, y: f64| match m.step(y).unwrap() {
        StepOutcome::Apex(v) => v,
        StepOutcome::Failed(f) => panic!("{f}"),
    };
    let yn = fixed_point(&num, 0.885).unwrap();
    let ya = fixed_point(&app, 0.885).unwrap();
    let sn = slope(&|y| step(&num, y), yn);
    let sa = slope(&|y| step(&app, y), ya);
    eprintln!(
        "fixed points: numerical {yn:.5} m (slope {sn:.3}), approximate {ya:.5} m (slope {sa:.3})"
    );
    assert!((yn - ya).abs() < 0.01);
    assert!(sn.abs() < 1.0 && sa.abs() < 1.0);
}
