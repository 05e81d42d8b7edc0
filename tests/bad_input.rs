//! Bad input gives typed errors naming the parameter or the failure: never a panic or a NaN.

use quartic_gait::analysis::{AnalysisError, fixed_point, iterate_from_touchdown};
use quartic_gait::integrate::Tolerance;
use quartic_gait::math::Vec2;
use quartic_gait::model::ModelError;
use quartic_gait::model::running::RunningParams;
use quartic_gait::sim::{RunningSim, SimError};

fn name_of(e: ModelError) -> &'static str {
    match e {
        ModelError::InvalidParameter { name, .. } => name,
        ModelError::InvalidState(_) => "state",
    }
}

#[test]
fn non_physical_parameters_are_named() {
    let m = RunningParams::marathon();
    let cases = [
        (RunningParams { mass: 0.0, ..m }, "mass"),
        (
            RunningParams {
                mass: f64::NAN,
                ..m
            },
            "mass",
        ),
        (
            RunningParams {
                stiffness: -1.0,
                ..m
            },
            "stiffness",
        ),
        (
            RunningParams {
                amplitude: 0.05,
                ..m
            },
            "amplitude",
        ), // δ ≤ α = 0.0551
        (RunningParams { vbla_mu: 1.0, ..m }, "vbla_mu"),
        (RunningParams { vbla_mu: -0.1, ..m }, "vbla_mu"),
        (
            RunningParams {
                energy_regulation: -1.0,
                ..m
            },
            "energy_regulation",
        ),
        (
            RunningParams {
                leg_length: f64::INFINITY,
                ..m
            },
            "leg_length",
        ),
    ];
    for (p, name) in cases {
        assert_eq!(name_of(p.validated().unwrap_err()), name);
    }
}

#[test]
fn failures_are_typed() {
    let m = RunningParams::marathon();
    // Backwards running.
    assert!(matches!(
        RunningSim::at_apex(m, 0.0, -1.0, 0.9, Tolerance::DEFAULT),
        Err(SimError::BackwardRunning { .. })
    ));
    // An apex too low for the leg: the VBLA foot point is already under the floor.
    assert!(matches!(
        RunningSim::at_apex(m, 0.0, 5.0, 0.5, Tolerance::DEFAULT),
        Err(SimError::NeverTouchesDown { .. })
    ));
    // A touchdown state that rises.
    assert!(matches!(
        RunningSim::at_touchdown(m, 0.0, Vec2::new(5.0, 1.0), Tolerance::DEFAULT),
        Err(SimError::Model(ModelError::InvalidState(_)))
    ));
    // A fall: very soft leg, fast impact.
    let soft = RunningParams {
        stiffness: 2000.0,
        amplitude: 0.3,
        ..m
    };
    let e = iterate_from_touchdown(soft, Vec2::new(1.0, -4.0), 1e-4, 100, Tolerance::DEFAULT)
        .unwrap_err();
    assert!(
        matches!(e, AnalysisError::Sim(SimError::Fallen { .. })),
        "{e}"
    );
    // No flight: δ just above α gives a hop that never leaves the ground (α > A).
    let grounded = RunningParams {
        amplitude: 0.056,
        ..m
    };
    let e = fixed_point(grounded, None).unwrap_err();
    assert!(
        e.to_string().contains("no") || e.to_string().contains("liftoff"),
        "{e}"
    );
}
