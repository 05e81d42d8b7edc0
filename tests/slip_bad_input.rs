//! The SLIP library rejects bad input with typed errors naming the parameter: never a panic.

use quartic_gait::analysis::slip::{
    ApexReturnMap, NumericalSlipMap, SlipError, StepFailure, StepOutcome, count_steps,
    stability_edge,
};
use quartic_gait::analysis::slip_approx::{
    ApproxSlipMap, a0_fixed_point, a0_min_energy, a0_swept_angle,
};
use quartic_gait::integrate::Tolerance;
use quartic_gait::model::ModelError;
use quartic_gait::model::slip::SlipParams;

fn name(e: SlipError) -> &'static str {
    match e {
        SlipError::Model(ModelError::InvalidParameter { name, .. }) => name,
        other => panic!("not a parameter error: {other:?}"),
    }
}

fn param_name(r: Result<SlipParams, ModelError>) -> &'static str {
    match r {
        Err(ModelError::InvalidParameter { name, .. }) => name,
        other => panic!("expected a parameter error, got {other:?}"),
    }
}

#[test]
fn parameters_out_of_range_are_named() {
    let nan = f64::NAN;
    // (m, k, ℓ0, α0 [deg]) and the parameter that must be named.
    type Case = ((f64, f64, f64, f64), &'static str);
    let cases: [Case; 13] = [
        ((0.0, 11e3, 1.0, 60.0), "mass"),
        ((-80.0, 11e3, 1.0, 60.0), "mass"),
        ((nan, 11e3, 1.0, 60.0), "mass"),
        ((80.0, 0.0, 1.0, 60.0), "stiffness"),
        ((80.0, -1.0, 1.0, 60.0), "stiffness"),
        ((80.0, f64::INFINITY, 1.0, 60.0), "stiffness"),
        ((80.0, 11e3, 0.0, 60.0), "leg_length"),
        ((80.0, 11e3, nan, 60.0), "leg_length"),
        ((80.0, 11e3, 1.0, 0.0), "angle_of_attack"),
        ((80.0, 11e3, 1.0, 90.0), "angle_of_attack"),
        ((80.0, 11e3, 1.0, -10.0), "angle_of_attack"),
        ((80.0, 11e3, 1.0, 120.0), "angle_of_attack"),
        ((80.0, 11e3, 1.0, nan), "angle_of_attack"),
    ];
    for ((m, k, l, a), want) in cases {
        assert_eq!(param_name(SlipParams::with_degrees(m, k, l, a, 9.81)), want);
    }
    assert_eq!(
        param_name(SlipParams::new(80.0, 11e3, 1.0, 1.6, 9.81)),
        "angle_of_attack"
    );
    assert_eq!(
        param_name(SlipParams::new(80.0, 11e3, 1.0, 1.0, 0.0)),
        "gravity"
    );
}

#[test]
fn bad_apex_speed_energy_and_height_are_named() {
    let p = SlipParams::human(11e3, 60.0).unwrap();
    let tol = Tolerance::DEFAULT;
    for v in [0.0, -5.0, f64::NAN] {
        assert_eq!(
            name(NumericalSlipMap::from_apex(p, 1.0, v, tol).unwrap_err()),
            "speed"
        );
        assert_eq!(
            name(ApproxSlipMap::from_apex(p, 1.0, v).unwrap_err()),
            "speed"
        );
    }
    assert_eq!(
        name(NumericalSlipMap::new(p, f64::NAN, tol).unwrap_err()),
        "energy"
    );
    assert_eq!(name(ApproxSlipMap::new(p, -1.0).unwrap_err()), "energy");
    let m = ApproxSlipMap::from_apex(p, 1.0, 5.0).unwrap();
    assert_eq!(name(m.step(f64::NAN).unwrap_err()), "apex_height");
    assert_eq!(
        name(count_steps(&m, 0.0, 5, &mut |_| {}).unwrap_err()),
        "apex_height"
    );
    let n = NumericalSlipMap::from_apex(p, 1.0, 5.0, tol).unwrap();
    assert_eq!(name(n.step(f64::INFINITY).unwrap_err()), "apex_height");
}

#[test]
fn apexes_outside_the_domain_are_step_failures_not_errors() {
    let p = SlipParams::human(11e3, 60.0).unwrap();
    let num = NumericalSlipMap::from_apex(p, 1.0, 5.0, Tolerance::DEFAULT).unwrap();
    let app = ApproxSlipMap::from_apex(p, 1.0, 5.0).unwrap();
    let maps: [&dyn Fn(f64) -> StepOutcome; 2] =
        [&|y| num.step(y).unwrap(), &|y| app.step(y).unwrap()];
    for step in maps {
        assert!(matches!(
            step(0.5),
            StepOutcome::Failed(StepFailure::NoTouchdown { .. })
        ));
        assert!(matches!(
            step(3.0),
            StepOutcome::Failed(StepFailure::NotEnoughEnergy { .. })
        ));
    }
    // A NaN from the approximate map's own arithmetic is never a silent apex.
    assert!(matches!(app.next_apex(f64::NAN), StepOutcome::Failed(_)));
}

#[test]
fn a0_relations_reject_bad_angles_and_low_energies() {
    for a in [0.0, -0.1, std::f64::consts::FRAC_PI_2, 2.0, f64::NAN] {
        assert_eq!(name(a0_min_energy(a).unwrap_err()), "angle_of_attack");
        assert_eq!(
            name(a0_fixed_point(a, 1.61).unwrap_err()),
            "angle_of_attack"
        );
    }
    let a = 60f64.to_radians();
    assert!(matches!(
        a0_fixed_point(a, 1.5),
        Err(SlipError::BelowMinimumEnergy { .. })
    ));
    assert_eq!(name(a0_fixed_point(a, f64::NAN).unwrap_err()), "energy");
    assert_eq!(name(a0_swept_angle(-1.0, a, 1.61).unwrap_err()), "k_tilde");
}

#[test]
fn an_unbracketed_edge_search_is_an_error() {
    assert!(matches!(
        stability_edge(|_| Ok(false), 1.0, 2.0, 0.1, 0.01),
        Err(SlipError::NotBracketed { .. })
    ));
    assert!(matches!(
        stability_edge(|_| Ok(true), 1.0, 2.0, 0.1, 0.01),
        Err(SlipError::NotBracketed { .. })
    ));
    assert!(matches!(
        stability_edge(|_| Ok(true), 1.0, 2.0, 0.0, 0.01),
        Err(SlipError::NotBracketed { .. })
    ));
    let edge = stability_edge(|x| Ok(x < 1.234), 1.0, 2.0, 0.1, 1e-6).unwrap();
    assert!((edge - 1.234).abs() < 1e-6);
}
