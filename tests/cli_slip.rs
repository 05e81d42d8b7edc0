//! `quartic_gait slip`: the JSON interface, the tables and the errors.

mod common;
use common::cli::{json, run};

const STEPS: [&str; 8] = [
    "slip",
    "steps",
    "--stiffness",
    "11000",
    "--angle",
    "60",
    "--speed",
    "5",
];

#[test]
fn steps_json_counts_25_stable_steps_at_11_kn_per_m() {
    for approx in [false, true] {
        let mut args = STEPS.to_vec();
        if approx {
            args.push("--approx");
        }
        args.push("--json");
        let v = json(&args);
        assert_eq!(v["steps"].as_u64(), Some(25), "{v}");
        assert_eq!(v["stable"].as_bool(), Some(true));
        let h = v["apex_heights"].as_array().unwrap();
        assert_eq!(h.len(), 25);
        // Converging to the steady state near 0.885 m (numerical) above ℓ0·sin 60° = 0.866 m.
        let last = h[24].as_f64().unwrap();
        assert!((0.866..0.9).contains(&last), "{last}");
        assert!(v["stopped_by"].is_null());
    }
}

#[test]
fn steps_json_reports_the_failure_and_max_steps() {
    let v = json(&[
        "slip",
        "steps",
        "--stiffness",
        "14000",
        "--angle",
        "60",
        "--speed",
        "5",
        "--json",
    ]);
    assert_eq!(v["stable"].as_bool(), Some(false));
    let n = v["steps"].as_u64().unwrap();
    assert!(n < 25);
    assert_eq!(v["apex_heights"].as_array().unwrap().len() as u64, n);
    assert_eq!(v["stopped_by"]["kind"].as_str(), Some("backward"), "{v}");

    let mut args = STEPS.to_vec();
    args.extend([
        "--max-steps",
        "3",
        "--mass",
        "80",
        "--leg-length",
        "1",
        "--json",
    ]);
    let v = json(&args);
    assert_eq!(v["steps"].as_u64(), Some(3));
    assert_eq!(v["stable"].as_bool(), Some(false));
}

#[test]
fn steps_table_is_human_readable() {
    let (code, out, err) = run(&STEPS);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("apex y [m]"), "{out}");
    assert!(out.contains("steps: 25 (stable"), "{out}");
}

#[test]
fn a0_json_is_the_fig4_example() {
    let v = json(&["slip", "a0", "--angle", "60", "--energy", "1.61", "--json"]);
    let k_tilde = v["k_tilde"].as_f64().unwrap();
    assert!((k_tilde - 10.8).abs() <= 0.05, "{v}");
    assert!((v["fixed_point_over_leg_length"].as_f64().unwrap() - 0.872).abs() <= 0.0005);
    // k = k̃·m·g/ℓ0 for m = 80 kg, ℓ0 = 1 m.
    assert!((v["stiffness"].as_f64().unwrap() - k_tilde * 80.0 * 9.81).abs() < 1e-6);
    assert_eq!(v["stable"].as_bool(), Some(true));
    // Scaled to another body: y* in metres follows ℓ0.
    let w = json(&[
        "slip",
        "a0",
        "--angle",
        "60",
        "--energy",
        "1.61",
        "--mass",
        "60",
        "--leg-length",
        "0.9",
        "--json",
    ]);
    assert!((w["fixed_point"].as_f64().unwrap() - 0.9 * 0.8715).abs() < 1e-3);
    assert!((w["stiffness"].as_f64().unwrap() - k_tilde * 60.0 * 9.81 / 0.9).abs() < 1e-6);
    let (code, out, _) = run(&["slip", "a0", "--angle", "60", "--energy", "1.61"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("k̃ (eq. 33)") && out.contains("y*/ℓ0 (eq. 30)"),
        "{out}"
    );
}

#[test]
fn bad_input_is_an_error_naming_the_parameter() {
    let cases: [(&[&str], &str); 9] = [
        (&["--stiffness", "-5"], "stiffness"),
        (&["--stiffness", "0"], "stiffness"),
        (&["--angle", "90"], "angle_of_attack"),
        (&["--angle", "0"], "angle_of_attack"),
        (&["--angle", "NaN"], "angle_of_attack"),
        (&["--speed", "NaN"], "speed"),
        (&["--speed", "-1"], "speed"),
        (&["--mass", "0"], "mass"),
        (&["--leg-length", "-1"], "leg_length"),
    ];
    for (over, name) in cases {
        let mut args = STEPS.to_vec();
        // Later occurrences of an option are refused by clap, so replace in place.
        for pair in over.chunks(2) {
            if let Some(i) = args.iter().position(|a| *a == pair[0]) {
                args[i + 1] = pair[1];
            } else {
                args.extend(pair);
            }
        }
        let (code, _, err) = run(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(err.contains(&format!("`{name}`")), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    let (code, _, err) = run(&["slip", "a0", "--angle", "60", "--energy", "1.4"]);
    assert_eq!(code, 2);
    assert!(err.contains("eq. 32"), "{err}");
    let (code, _, err) = run(&["slip", "a0", "--angle", "95", "--energy", "1.61"]);
    assert_eq!(code, 2);
    assert!(err.contains("angle_of_attack"), "{err}");
    let mut args = STEPS.to_vec();
    args.extend(["--max-steps", "0"]);
    let (code, _, err) = run(&args);
    assert_eq!(code, 2);
    assert!(err.contains("--max-steps"), "{err}");
}
