//! `quartic_gait perturb`: recovery from a 1 cm step down at the marathon gait, the failure
//! report of a step that is too large, a push that recovers, parameter steps, the step sweep,
//! the per-stride history the figures draw, and bad input.

use quartic_gait::analysis::perturb::{
    self, Experiment, FailureKind, Outcome, Perturbation, PushPhase, StepSweep,
};
use quartic_gait::math::Vec2;
use quartic_gait::model::running::RunningParams;
use serde_json::Value;
use std::process::{Command, Output};

fn qg(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quartic_gait"))
        .args(args)
        .output()
        .expect("run quartic_gait")
}

fn json(args: &[&str]) -> Value {
    let mut all = vec!["perturb", "--json"];
    all.extend_from_slice(args);
    let out = qg(&all);
    assert!(
        out.status.success(),
        "{all:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

fn fails(args: &[&str], needle: &str) {
    let mut all = vec!["perturb"];
    all.extend_from_slice(args);
    let out = qg(&all);
    assert!(!out.status.success(), "{all:?} should fail");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(needle), "{all:?}: {err}");
}

#[test]
fn a_1_cm_step_down_at_the_marathon_gait_recovers() {
    let v = json(&["--step-down", "1"]);
    assert_eq!(v["outcome"], "recovered", "{v:#}");
    let n = v["strides_to_recover"].as_u64().expect("strides");
    assert!(n > 1 && n < 300, "{n}");
    // The last apexes are within 1e-3 of the fixed point, relative to the new floor.
    let apexes = v["apexes"].as_array().expect("apexes");
    let last = &apexes[apexes.len() - 1];
    let (v0, h0) = (
        v["fixed_point"]["speed"].as_f64().unwrap_or(f64::NAN),
        v["fixed_point"]["apex_height"].as_f64().unwrap_or(f64::NAN),
    );
    assert!((last["speed"].as_f64().unwrap_or(f64::NAN) - v0).abs() <= 1e-3);
    assert!((last["apex_height"].as_f64().unwrap_or(f64::NAN) - h0).abs() <= 1e-3);
    // The first perturbed apex is off by about the step.
    assert!(apexes[0]["deviation"].as_f64().unwrap_or(0.0) > 5e-3);
    // The speed controller recovers faster.
    let c = json(&["--step-down", "1", "--controller"]);
    assert_eq!(c["outcome"], "recovered");
    assert!(c["strides_to_recover"].as_u64().unwrap_or(u64::MAX) < n);
    // The table says so.
    let out = qg(&["perturb", "--step-down", "1"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("RECOVERED") && text.contains(&format!("stride {n} on")),
        "{text}"
    );
}

#[test]
fn a_step_that_is_too_large_fails_with_a_clear_report() {
    for (flag, cm) in [("--step-down", "40"), ("--step-up", "20")] {
        let v = json(&[flag, cm]);
        assert_eq!(v["outcome"], "failed", "{v:#}");
        let f = &v["failure"];
        assert_eq!(f["kind"], "no_touchdown", "{f:#}");
        assert_eq!(f["stride"], 1);
        assert!(f["t"].as_f64().is_some_and(|t| t > 0.0));
        assert!(
            f["message"]
                .as_str()
                .is_some_and(|m| m.contains("below the floor"))
        );
        let out = qg(&["perturb", flag, cm]);
        assert!(
            out.status.success(),
            "a failed gait is a result, not an error"
        );
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.contains("FAILED in stride 1"), "{text}");
        assert!(text.contains("Try a smaller perturbation"), "{text}");
    }
}

#[test]
fn pushes_recover_at_every_phase() {
    for phase in ["apex", "touchdown", "mid-stance", "liftoff"] {
        let v = json(&["--push-x", "10", "--phase", phase]);
        assert_eq!(v["outcome"], "recovered", "{phase}: {v:#}");
    }
    let v = json(&["--push-y", "-15", "--phase", "mid-stance", "--controller"]);
    assert_eq!(v["outcome"], "recovered", "{v:#}");
    // A forward push changes the first apex speed in its direction.
    let v = json(&["--push-x", "20"]);
    let v1 = v["apexes"][0]["speed"].as_f64().unwrap_or(0.0);
    assert!(v1 > v["fixed_point"]["speed"].as_f64().unwrap_or(f64::INFINITY));
}

#[test]
fn a_huge_downward_push_at_mid_stance_fails() {
    let base = Experiment {
        params: RunningParams::marathon(),
        perturbation: Perturbation::Push {
            impulse: Vec2::new(0.0, -400.0),
            phase: PushPhase::MidStance,
        },
        at_stride: 2,
        max_strides: 50,
        tol: 1e-3,
        controller: false,
    };
    let r = perturb::run(&base).expect("runs");
    match &r.outcome {
        Outcome::Failed(f) => assert!(
            matches!(f.kind, FailureKind::Fall | FailureKind::NoTouchdown),
            "{f:?}"
        ),
        o => panic!("a 400 N·s downward push must fail: {o:?}"),
    }
    assert!(!r.survived());
}

#[test]
fn parameter_steps_recover_to_the_new_fixed_point() {
    let v = json(&["-p", "amplitude:=0.125"]);
    assert_eq!(v["outcome"], "recovered", "{v:#}");
    let (v0, v1) = (
        v["fixed_point"]["speed"].as_f64().unwrap_or(0.0),
        v["target"]["speed"].as_f64().unwrap_or(0.0),
    );
    assert!(v1 > v0 + 0.01, "a larger δ runs faster: {v0} → {v1}");
    let v = json(&["-p", "stiffness:=10000", "--controller"]);
    assert_eq!(v["outcome"], "recovered", "{v:#}");
    let target = v["target"]["speed"].as_f64().unwrap_or(0.0);
    let start = v["fixed_point"]["speed"].as_f64().unwrap_or(0.0);
    assert!(
        (target - start).abs() < 1e-6,
        "the controller holds the speed"
    );
}

#[test]
fn the_sweep_finds_the_largest_steps() {
    let v = json(&[
        "--sweep-steps",
        "--sweep-max",
        "30",
        "--sweep-increment",
        "2",
        "--sweep-resolution",
        "0.1",
        "--max-strides",
        "100",
    ]);
    for key in [
        "open_loop_step_down",
        "open_loop_step_up",
        "controller_step_down",
        "controller_step_up",
    ] {
        let l = &v[key];
        let survived = l["largest_survived_cm"].as_f64().expect("number");
        assert!(survived >= 1.0, "{key}: {l:#}");
        let fail = l["first_failure"]["height_cm"].as_f64().expect("a failure");
        assert!(
            fail > survived && fail - survived <= 0.1 + 1e-9,
            "{key}: {l:#}"
        );
    }
    // The library agrees with a single run on each side of the limit.
    let base = Experiment {
        params: RunningParams::marathon(),
        perturbation: Perturbation::GroundStep { height: 0.0 },
        at_stride: 3,
        max_strides: 100,
        tol: 1e-3,
        controller: false,
    };
    let s = StepSweep {
        max: 0.3,
        increment: 0.02,
        resolution: 0.001,
    };
    let l = perturb::largest_step(&base, true, s, &mut || {}).expect("sweep");
    let mut e = base;
    e.perturbation = Perturbation::GroundStep {
        height: -l.largest_survived,
    };
    assert!(perturb::run(&e).expect("run").survived());
    let (h, _) = l.first_failure.expect("a failure");
    e.perturbation = Perturbation::GroundStep { height: -h };
    assert!(!perturb::run(&e).expect("run").survived());
}

#[test]
fn reports_keep_the_history_the_figures_draw() {
    let mut e = Experiment {
        params: RunningParams::marathon(),
        perturbation: Perturbation::GroundStep { height: -0.01 },
        at_stride: 3,
        max_strides: 300,
        tol: 1e-3,
        controller: false,
    };
    let r = perturb::run(&e).expect("runs");
    // K + 1 unperturbed apexes, oldest first, on the fixed point.
    let before: Vec<usize> = r.lead_in.iter().map(|a| a.before).collect();
    assert_eq!(before, [3, 2, 1, 0]);
    for a in &r.lead_in {
        assert!((a.speed - r.start.0).abs() < 1e-6 && (a.apex_height - r.start.1).abs() < 1e-6);
        assert_eq!(a.amplitude, e.params.amplitude);
    }
    assert!(r.lead_in.windows(2).all(|w| w[1].t > w[0].t));
    assert!(r.lead_in[3].t < r.apexes[0].t);
    assert_eq!(r.commanded_speed, None);
    e.controller = true;
    let c = perturb::run(&e).expect("runs");
    let v_c = c.commanded_speed.expect("the controller's command");
    assert!(
        (v_c - c.start.0).abs() < 1e-12,
        "it holds the unperturbed speed"
    );
    // The sweep keeps every run: the grid up to the first failure, then the bisection.
    let s = StepSweep {
        max: 0.3,
        increment: 0.05,
        resolution: 0.01,
    };
    e.controller = false;
    e.max_strides = 40;
    let l = perturb::largest_step(&e, false, s, &mut || {}).expect("sweep");
    let (h, _) = l.first_failure.clone().expect("a failure");
    assert!(l.runs.len() > 2 && l.runs.len() as u64 <= perturb::sweep_runs(&s));
    assert_eq!(l.runs[0].height, 0.05);
    let failed = |r: &perturb::StepRun| matches!(r.outcome, Outcome::Failed(_));
    assert!(l.runs.iter().any(|r| r.height == h && failed(r)));
    assert!(
        l.runs
            .iter()
            .any(|r| r.height == l.largest_survived && !failed(r))
    );
}

#[test]
fn bad_input_is_refused_with_what_to_change() {
    fails(
        &["--step-down", "NaN"],
        "--step-down must be a finite height > 0",
    );
    fails(
        &["--step-up", "-2"],
        "--step-up must be a finite height > 0 in cm, got -2",
    );
    fails(&["--step-up", "0"], "--step-up must be a finite height > 0");
    fails(&["--push-x", "inf"], "finite impulses");
    fails(
        &["--step-down", "1", "--at-stride", "-1"],
        "whole number of strides",
    );
    fails(
        &["--step-down", "1", "--max-strides", "-3"],
        "--max-strides",
    );
    fails(&["--step-down", "1", "--at-stride", "2.5"], "--at-stride");
    fails(
        &["--step-down", "1", "--max-strides", "0"],
        "--max-strides must be at least 1",
    );
    fails(
        &["--step-down", "1", "--tol", "NaN"],
        "--tol must be a finite number > 0",
    );
    fails(&[], "choose a perturbation");
    fails(
        &["--step-down", "1", "--push-x", "3"],
        "one perturbation at a time",
    );
    fails(&["-p", "nonsense:=1"], "unknown parameter `nonsense`");
    fails(&["-p", "stiffness:=-5"], "stiffness");
    fails(
        &[
            "--sweep-steps",
            "--sweep-increment",
            "5",
            "--sweep-max",
            "2",
        ],
        "empty sweep",
    );
    fails(
        &["--sweep-steps", "--sweep-max", "NaN"],
        "--sweep-max must be",
    );
    fails(&["--step-down", "1", "--phase", "sideways"], "sideways");
}
