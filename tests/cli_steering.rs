//! `quartic_gait steering-map`: its JSON against the library's steering map, its table, its
//! figure, and its refusal of bad input.

mod common;
use common::cli::{json, run};
use quartic_gait::analysis::spatial::{FRICTION_COEFFICIENT, steering_curve};
use quartic_gait::model::running::RunningParams;

#[test]
fn json_is_the_library_steering_map_and_the_figure_is_drawn() {
    let dir = std::env::temp_dir().join(format!("qg_cli_steering_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("steering.png");
    let svg = dir.join("steering.svg");
    let v = json(&[
        "steering-map",
        "--speeds",
        "5.0",
        "--points",
        "4",
        "--json",
        "--figure",
        png.to_str().unwrap(),
    ]);
    let lib = steering_curve(&RunningParams::marathon(), 5.0, 4, FRICTION_COEFFICIENT).unwrap();
    assert_eq!(v["friction"], FRICTION_COEFFICIENT);
    let c = &v["curves"][0];
    assert_eq!(c["speed"], 5.0);
    let l = &c["limit"];
    assert_eq!(l["reason"], "unstable");
    let g = &l["gait"];
    for (key, want) in [
        ("steering", lib.limit.gait.steering),
        ("yaw_rate", lib.limit.gait.yaw_rate),
        ("heading_change", lib.limit.gait.heading_change),
        ("peak_force", lib.limit.gait.peak_force),
        ("lateral_acceleration", lib.limit.gait.lateral_acceleration),
        ("friction_required", lib.limit.gait.friction_required),
    ] {
        let got = g[key].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-12 * want.abs().max(1.0),
            "{key}: {got} vs {want}"
        );
    }
    let gaits = c["gaits"].as_array().unwrap();
    assert_eq!(gaits.len(), 4);
    assert_eq!(gaits[0]["steering"], 0.0);
    assert_eq!(v["figure"]["format"], "png");
    // A drawn figure, not an empty canvas: a 1600 × 700 PNG of curves and text is tens of kB.
    let size = std::fs::metadata(&png).unwrap().len();
    assert!(size > 20_000, "PNG of {size} bytes");
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    // The table, and an SVG.
    let (code, out, err) = run(&[
        "steering-map",
        "--speeds",
        "5.0",
        "--points",
        "3",
        "--figure",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("5 m/s: limit φ"), "{out}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.contains("<svg") && text.contains("steering offset"),
        "SVG"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_is_refused_with_a_reason() {
    for (args, what) in [
        (vec!["steering-map", "--speeds=-1"], "speed"),
        (
            vec!["steering-map", "--speeds", "5", "--points", "1"],
            "points",
        ),
        (
            vec!["steering-map", "--speeds", "5", "--friction", "0"],
            "friction",
        ),
        (
            vec!["steering-map", "--figure", "/nonexistent-dir/x.png"],
            "directory",
        ),
        (vec!["steering-map", "--figure", "x.gif"], ".png or .svg"),
    ] {
        let (code, _, err) = run(&args);
        assert_ne!(code, 0, "{args:?}");
        assert!(err.contains(what), "{args:?}: {err}");
    }
}
