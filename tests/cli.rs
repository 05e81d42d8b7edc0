//! The command-line tool's machine-readable interface and its errors.

mod common;
use common::cli::{json, run};

#[test]
fn design_json_has_the_table_ii_keys() {
    let v = json(&[
        "design",
        "--speed",
        "5.55",
        "--mass",
        "55.17",
        "--leg-length",
        "1",
        "--contact-time",
        "0.170",
        "--duty-factor",
        "0.25",
        "--json",
    ]);
    for k in [
        "f_max",
        "touchdown_angle_deg",
        "touchdown_vy",
        "vbla_mu",
        "max_compression",
        "stiffness",
        "omega",
        "alpha",
        "amplitude",
    ] {
        assert!(v[k].as_f64().is_some_and(f64::is_finite), "key {k}: {v}");
    }
    assert!((v["stiffness"].as_f64().unwrap() / 9824.0 - 1.0).abs() < 1e-3);
}

#[test]
fn design_yaml_is_a_parameter_file_the_cli_reads_back() {
    let (code, yaml, err) = run(&[
        "design",
        "--speed",
        "5.55",
        "--mass",
        "55.17",
        "--leg-length",
        "1",
        "--contact-time",
        "0.170",
        "--duty-factor",
        "0.25",
    ]);
    assert_eq!(code, 0, "{err}");
    let dir = std::env::temp_dir().join(format!("qg_cli_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("design.yaml");
    std::fs::write(&f, yaml).unwrap();
    let v = json(&[
        "limit-cycle",
        "--params-file",
        f.to_str().unwrap(),
        "--json",
    ]);
    // The designed gait runs near the desired speed (Table III: 5.461 at the rounded values).
    let vx = v["fixed_point"]["xdot"].as_f64().unwrap();
    assert!((vx / 5.461 - 1.0).abs() < 5e-3, "{vx}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn limit_cycle_json_on_defaults_is_the_marathon_gait() {
    let v = json(&["limit-cycle", "--json"]);
    for k in [
        "apex_height",
        "period",
        "contact_time",
        "flight_time",
        "duty_factor",
        "peak_force",
        "touchdown_angle_deg",
        "touchdown_vy",
        "max_compression",
    ] {
        assert!(v[k].as_f64().is_some_and(f64::is_finite), "key {k}: {v}");
    }
    assert!((v["fixed_point"]["x"].as_f64().unwrap() / 1.396 - 1.0).abs() < 5e-3);
    assert!((v["period"].as_f64().unwrap() / 0.346 - 1.0).abs() < 5e-3);
}

#[test]
fn limit_cycle_iterates_table_i_from_the_params_file() {
    let v = json(&[
        "limit-cycle",
        "--params-file",
        concat!(env!("CARGO_MANIFEST_DIR"), "/params/table1.yaml"),
        "-p",
        "energy_regulation:=10",
        "--iterate-from",
        "0,2.5,0,-4.46",
        "--tol",
        "1e-4",
        "--json",
    ]);
    let k = v["strides_to_converge"].as_u64().unwrap();
    assert!((k as f64 / 54.0 - 1.0).abs() <= 0.25, "k = {k}");
    assert!((v["stopping_state"]["xdot"].as_f64().unwrap() / 2.655 - 1.0).abs() < 5e-3);
    // --tol 0 runs exactly --max-strides strides.
    let v = json(&[
        "limit-cycle",
        "--params-file",
        concat!(env!("CARGO_MANIFEST_DIR"), "/params/table1.yaml"),
        "--iterate-from",
        "0,2.5,0,-4.46",
        "--tol",
        "0",
        "--max-strides",
        "37",
        "--json",
    ]);
    assert_eq!(v["strides_to_converge"].as_u64(), Some(37));
}

#[test]
fn simulate_writes_samples_and_events() {
    let dir = std::env::temp_dir().join(format!("qg_sim_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("run.csv");
    let (code, _, err) = run(&["simulate", "--strides", "3", "--csv", f.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&f).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert!(rows[0].starts_with("t,row,phase,stride,x,xdot,y,ydot,foot_x,foot_y,s,sdot,fx,fy"));
    let count = |kind: &str| {
        rows.iter()
            .filter(|r| r.split(',').nth(1) == Some(kind))
            .count()
    };
    assert_eq!(count("apex"), 3);
    assert_eq!(count("touchdown"), 3);
    assert_eq!(count("liftoff"), 3);
    // ~1 ms samples over 3 strides of 346 ms.
    assert!(
        (1000..1100).contains(&count("sample")),
        "{}",
        count("sample")
    );
    assert!(!text.contains("NaN") && !text.contains("inf"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_gives_a_clear_error_and_nonzero_exit() {
    let cases: [(&[&str], &str); 6] = [
        (&["limit-cycle", "-p", "mass:=-3"], "mass"),
        (&["limit-cycle", "-p", "amplitude:=0.01"], "amplitude"),
        (&["limit-cycle", "-p", "vbla_mu:=1.2"], "vbla_mu"),
        (
            &["limit-cycle", "-p", "stiffnes:=9000"],
            "unknown parameter `stiffnes`",
        ),
        (&["limit-cycle", "-p", "mass:=heavy"], "mass"),
        (
            &["limit-cycle", "--params-file", "/nonexistent/q.yaml"],
            "/nonexistent/q.yaml",
        ),
    ];
    for (args, needle) in cases {
        let (code, out, err) = run(args);
        assert_ne!(code, 0, "{args:?} succeeded: {out}");
        assert!(
            err.contains(needle),
            "{args:?}: stderr does not name `{needle}`: {err}"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn malformed_params_file_is_reported_with_file_and_line() {
    let dir = std::env::temp_dir().join(format!("qg_bad_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("bad.yaml");
    std::fs::write(
        &f,
        "quartic_gait_node:\n  ros__parameters:\n    mass: 55.17\n    stiffness: [1, oops\n",
    )
    .unwrap();
    let (code, _, err) = run(&["limit-cycle", "--params-file", f.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(err.contains("bad.yaml:"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn limit_cycle_reports_floquet_multipliers_and_the_return_map_jacobian() {
    let v = json(&["limit-cycle", "--json"]);
    let mult = v["floquet_multipliers"].as_array().unwrap();
    assert_eq!(mult.len(), 2);
    // Real here (marathon: 0.962, −0.426); both inside the unit circle.
    for m in mult {
        let r = m
            .as_f64()
            .unwrap_or_else(|| m["re"].as_f64().unwrap().hypot(m["im"].as_f64().unwrap()));
        assert!(r.abs() < 1.0, "{m}");
    }
    let j = &v["return_map_jacobian"];
    let tr = j[0][0].as_f64().unwrap() + j[1][1].as_f64().unwrap();
    let sum = mult[0].as_f64().unwrap() + mult[1].as_f64().unwrap();
    assert!((tr - sum).abs() < 1e-9, "trace {tr} vs multipliers {sum}");
}

#[test]
fn speed_regulate_prints_the_amplitude_and_the_limit_cycle() {
    let v = json(&["speed-regulate", "--target-speed", "5.55", "--json"]);
    assert!((v["amplitude"].as_f64().unwrap() / 0.1247 - 1.0).abs() < 5e-3);
    assert!((v["fixed_point"]["xdot"].as_f64().unwrap() - 5.55).abs() < 1e-8);
    for k in [
        "period",
        "contact_time",
        "duty_factor",
        "peak_force",
        "touchdown_angle_deg",
        "touchdown_vy",
        "max_compression",
    ] {
        assert!(v[k].as_f64().is_some_and(f64::is_finite), "{k}");
    }
    let (code, _, err) = run(&["speed-regulate", "--target-speed", "40"]);
    assert_ne!(code, 0);
    assert!(err.contains("out of reach"), "{err}");
}
