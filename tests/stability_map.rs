//! `stability-map`: the SLIP map reproduces Geyer et al. (2005) Fig. 5's stable ranges along
//! α0 = 60° and k = 11 kN/m (within the grid spacing + 0.15 kN/m / 0.25°); the quartic maps
//! find the marathon gait's fixed point; CSV, JSON and bad ranges.

mod common;
use common::assert_near;
use common::cli::run;
use quartic_gait::analysis::stability_map::{Axis, SlipSweep};

/// The first and last values of the connected stable interval containing `inside` (as the
/// stability issue measures it: isolated stable cells beyond the first unstable one, near the
/// sharp edges of Fig. 5, belong to another interval).
fn stable_interval(axis: Axis, stable: &[bool], inside: f64) -> (f64, f64) {
    let mid = ((inside - axis.start) / axis.step()).round() as usize;
    assert!(stable[mid], "{inside} is not stable");
    let mut a = mid;
    while a > 0 && stable[a - 1] {
        a -= 1;
    }
    let mut b = mid;
    while b + 1 < stable.len() && stable[b + 1] {
        b += 1;
    }
    assert!(
        a > 0 && b + 1 < stable.len(),
        "the stable interval reaches the grid's end"
    );
    (axis.value(a), axis.value(b))
}

#[test]
fn slip_map_along_60_degrees_and_11_kn_per_m_matches_fig5() {
    let k_axis: Axis = "9000:14000:101".parse().unwrap(); // 50 N/m
    let a_axis: Axis = "56:63:71".parse().unwrap(); // 0.1°
    let at60: Axis = "60:60:1".parse().unwrap();
    let at11: Axis = "11000:11000:1".parse().unwrap();
    // (approximate?, k range [kN/m], α0 range [deg]) from §4.4.
    for (approx, (k_lo, k_hi), (a_lo, a_hi)) in [
        (false, (10.5, 12.5), (58.0, 60.7)),
        (true, (10.6, 12.2), (58.6, 60.3)),
    ] {
        let sw = SlipSweep::fig5(approx);
        let m = sw.run(k_axis, at60, &|| {});
        let flags: Vec<bool> = m.cells.iter().map(|c| c.stable).collect();
        let (lo, hi) = stable_interval(k_axis, &flags, 11_500.0);
        let tol = 0.15 + k_axis.step() / 1e3;
        let name = if approx { "approximate" } else { "numerical" };
        assert_near(&format!("{name} k_min [kN/m]"), lo / 1e3, k_lo, tol);
        assert_near(&format!("{name} k_max [kN/m]"), hi / 1e3, k_hi, tol);
        let m = sw.run(at11, a_axis, &|| {});
        let flags: Vec<bool> = m.cells.iter().map(|c| c.stable).collect();
        let (lo, hi) = stable_interval(a_axis, &flags, 59.5);
        let tol = 0.25 + a_axis.step();
        assert_near(&format!("{name} α0_min [deg]"), lo, a_lo, tol);
        assert_near(&format!("{name} α0_max [deg]"), hi, a_hi, tol);
    }
}

#[test]
fn slip_map_csv_and_json_through_the_cli() {
    let dir = std::env::temp_dir().join(format!("quartic_gait_map_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("slip.csv");
    let (code, out, err) = run(&[
        "stability-map",
        "slip",
        "--k",
        "9000:14000:101",
        "--angle",
        "60:60:1",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("stable k ranges"), "{out}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("stiffness,angle_deg,steps,stable,stopped_by")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.splitn(5, ',').collect()).collect();
    assert_eq!(rows.len(), 101);
    let stable: Vec<f64> = rows
        .iter()
        .filter(|r| r[3] == "true")
        .map(|r| r[0].parse().unwrap())
        .collect();
    assert_near("CSV k_min [kN/m]", stable[0] / 1e3, 10.5, 0.2);
    assert_near(
        "CSV k_max [kN/m]",
        stable[stable.len() - 1] / 1e3,
        12.5,
        0.2,
    );
    // A row that stops early says why.
    assert!(rows.iter().any(|r| r[3] == "false" && !r[4].is_empty()));
    let (code, out, err) = run(&[
        "stability-map",
        "slip",
        "--k",
        "10000:12000:5",
        "--angle",
        "59:61:3",
        "--approx",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["cells"].as_array().unwrap().len(), 15);
    assert_eq!(v["cells_total"], 15);
    assert_eq!(v["method"], "approximate");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn bad_ranges_are_clear_errors() {
    for (range, msg) in [
        ("20000:5000:200", "inverted"),
        ("5000:5000:10", "inverted"),
        ("5000:20000:0", "empty"),
        ("5000:20000", "START:STOP:COUNT"),
        ("5000:x:10", "not a finite number"),
    ] {
        let (code, _, err) = run(&["stability-map", "slip", "--k", range, "--angle", "50:75:10"]);
        assert_ne!(code, 0, "{range}");
        assert!(err.contains(msg), "{range}: {err}");
    }
    let (code, _, err) = run(&[
        "stability-map",
        "slip",
        "--k",
        "5000:6000:2",
        "--angle",
        "50:95:3",
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("angle"), "{err}");
    let (code, _, err) = run(&[
        "stability-map",
        "gait",
        "--speed",
        "3:5:2",
        "--contact-time",
        "0.2:0.1:2",
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("inverted"), "{err}");
}

#[test]
fn eps_delta_map_finds_the_stable_marathon_gait() {
    let (code, out, err) = run(&[
        "stability-map",
        "eps-delta",
        "--eps",
        "5:5:1",
        "--delta",
        "0.1219:0.1219:1",
        "--strides",
        "20",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let c = &v["cells"][0];
    assert_eq!(c["fixed_point"], true, "{c}");
    let lam = c["max_multiplier"].as_f64().unwrap();
    assert!(lam > 0.0 && lam < 1.0, "{c}");
    assert_eq!(c["strides"], 20);
    assert_eq!(c["stable"], true);
    // The marathon fixed point of Fig. 8: ẋ* ≈ 5.46 m/s.
    assert!((c["apex"][0].as_f64().unwrap() - 5.461).abs() < 0.02, "{c}");
}

#[test]
fn gait_map_designs_each_cell() {
    let (code, out, err) = run(&[
        "stability-map",
        "gait",
        "--speed",
        "4.5:5.55:2",
        "--contact-time",
        "0.15:0.17:2",
        "--strides",
        "5",
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("4 cells") && out.contains("with a fixed point"),
        "{out}"
    );
    // A speed whose leg would sweep more than its length has no design.
    let (code, out, err) = run(&[
        "stability-map",
        "gait",
        "--speed",
        "5:14:2",
        "--contact-time",
        "0.17:0.17:1",
        "--json",
        "--strides",
        "3",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["cells"][1]["valid"], false);
    assert_eq!(v["cells_invalid"], 1);
}
