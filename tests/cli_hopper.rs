//! `quartic_gait hopper`: the JSON keys and the paper's numbers, the table, and bad input.

mod common;
use common::cli::run;

#[test]
fn hopper_json_has_the_paper_numbers() {
    let (code, out, err) = run(&["hopper", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let fp = v["fixed_point"].as_array().unwrap();
    assert_eq!(fp.len(), 2);
    assert!(fp.iter().all(|x| x.as_f64().is_some_and(f64::is_finite)));
    assert!(v["period"].as_f64().is_some_and(|t| t > 0.0));
    let m = &v["M"];
    let paper = [[0.0175, 0.0024], [3.28, 0.453]];
    for (i, row) in paper.iter().enumerate() {
        for (j, want) in row.iter().enumerate() {
            let got = m[i][j].as_f64().unwrap();
            assert!(((got - want) / want).abs() < 0.01, "M[{i}][{j}] = {got}");
        }
    }
    let mu = v["multipliers"].as_array().unwrap();
    assert_eq!(mu.len(), 2);
    assert!((mu[0].as_f64().unwrap() - 0.4714).abs() < 5e-5);
    let nu = v["monodromy_multipliers"].as_array().unwrap();
    assert_eq!(nu.len(), 4);
    let nu: Vec<f64> = nu.iter().map(|x| x.as_f64().unwrap()).collect();
    assert!((nu[0] - 1.0).abs() < 1e-9);
    assert!((nu[1] - 0.4714).abs() < 5e-5);
    assert!(nu[2].abs() < 1e-9 && nu[3].abs() < 1e-9);
}

#[test]
fn hopper_takes_parameters_and_prints_a_table() {
    let (code, out, err) = run(&[
        "hopper",
        "--mass",
        "75",
        "--mass-ratio",
        "0.9",
        "--stiffness",
        "15000",
        "--damping-flight",
        "150",
        "--damping-ground",
        "-20",
        "--leg-length",
        "1",
    ]);
    assert_eq!(code, 0, "{err}");
    for k in [
        "M = J + I",
        "multipliers μ",
        "Floquet multipliers ν",
        "T [s]",
    ] {
        assert!(out.contains(k), "{k} missing in\n{out}");
    }
}

#[test]
fn hopper_bad_input_names_the_parameter() {
    for (args, name) in [
        (["--mass", "0"], "mass"),
        (["--mass-ratio", "1.5"], "mass_ratio"),
        (["--stiffness", "-3"], "stiffness"),
        (["--mass", "NaN"], "mass"),
    ] {
        let (code, out, err) = run(&["hopper", args[0], args[1], "--json"]);
        assert_eq!(code, 2, "{args:?}: {out}");
        assert!(err.contains(name), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}
