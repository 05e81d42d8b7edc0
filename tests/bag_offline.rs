//! `quartic_gait simulate --bag`: a 100-stride bag read back by two independent readers
//! (`tests/peers/bag_check.py`: rosbags' AnyReader, and mcap + mcap-ros2-support), every value
//! compared with the library's own trajectory to 1e-12; plus the bad-input paths (an existing
//! directory, a full disk) that must leave no complete-looking bag.
//!
//! Python is `$QG_PYTHON`, else `.venv/bin/python`, else `python3`; without its packages the
//! reader test prints SKIPPED and passes, unless `QG_REQUIRE_PEERS=1`.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::manifest_dir;
use common::peers::python_with;

use quartic_gait::analysis::fixed_point;
use quartic_gait::bag::gait::{GaitBagSpec, record};
use quartic_gait::bag::{BagError, BagOptions};
use quartic_gait::integrate::Tolerance;
use quartic_gait::math::Vec3;
use quartic_gait::model::running::RunningParams;
use quartic_gait::model::running::spatial::LegPlacement;
use quartic_gait::sim::{EventKind, Phase, SpatialSim};
use serde_json::{Value, json};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("qg_bag_{}_{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

fn finite_or_zero(v: f64) -> f64 {
    if v.is_finite() { v } else { 0.0 }
}

/// The library's own trajectory: the 3-D template the node runs, unsteered, from the
/// limit-cycle apex at t = 0, advanced to t_k = k / rate; in the planar layout of the checker
/// (x, ẋ, z, ż; it checks y = 0 itself).
fn reference(params: RunningParams, strides: usize, rate_hz: f64) -> Value {
    let lc = fixed_point(params, None).expect("limit cycle");
    let (speed, height) = (lc.fixed_point[1], lc.apex_height);
    let mut sim = SpatialSim::at_apex(
        params,
        LegPlacement::VBLA,
        0.0,
        Vec3::new(0.0, 0.0, height),
        Vec3::new(speed, 0.0, 0.0),
        Tolerance::DEFAULT,
    )
    .expect("sim");
    let mut ticks = Vec::new();
    let mut events = Vec::new();
    let mut apexes = 0;
    let mut k: u64 = 0;
    let mut buf = Vec::new();
    loop {
        buf.clear();
        sim.advance_to(k as f64 / rate_hz, &mut buf)
            .expect("advance");
        for e in &buf {
            let kind = match e.kind {
                EventKind::Touchdown => 0,
                EventKind::Liftoff => 1,
                EventKind::Apex => 2,
                EventKind::Fall => 3,
                _ => continue,
            };
            events.push(json!([
                e.t,
                kind,
                e.stride,
                e.x[0],
                e.x[3],
                e.x[2],
                e.x[5],
                e.foot.x,
                e.foot.z,
                e.touchdown_angle
            ]));
            if e.kind == EventKind::Apex {
                apexes += 1;
            }
        }
        let s = sim.sample();
        ticks.push(json!([
            s.t,
            s.stride,
            if s.phase == Phase::Stance { 1 } else { 0 },
            s.x[0],
            s.x[3],
            s.x[2],
            s.x[5],
            s.foot.x,
            s.foot.z,
            s.leg_length,
            s.compression,
            s.compression_rate,
            s.force.x,
            s.force.z,
            s.stiffness,
            s.damping,
            s.rest_length,
            s.amplitude,
            s.energy_regulation,
            finite_or_zero(s.last_apex_speed),
            speed
        ]));
        k += 1;
        if apexes >= strides {
            break;
        }
    }
    json!({
        "tol": 1e-12,
        "frame": "odom",
        "hardware_id": "/quartic_gait_node",
        "ticks": ticks,
        "events": events,
    })
}

#[test]
fn a_100_stride_bag_reads_back_with_rosbags_and_mcap() {
    let Some(py) = python_with(
        "a_100_stride_bag_reads_back_with_rosbags_and_mcap",
        "rosbags, mcap, mcap_ros2, ruamel.yaml",
    ) else {
        return;
    };
    let dir = scratch("hundred");
    let bag = dir.join("marathon");
    let out = Command::new(env!("CARGO_BIN_EXE_quartic_gait"))
        .args(["simulate", "--strides", "100", "--bag"])
        .arg(&bag)
        .output()
        .expect("run quartic_gait");
    assert!(
        out.status.success(),
        "simulate --bag failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("/gait_state"), "{stdout}");
    let reference = reference(RunningParams::marathon(), 100, 1000.0);
    let ref_path = dir.join("reference.json");
    std::fs::write(&ref_path, reference.to_string()).expect("reference");
    let out = Command::new(&py)
        .arg(manifest_dir().join("tests/peers/bag_check.py"))
        .arg(&bag)
        .arg(&ref_path)
        .output()
        .expect("run bag_check.py");
    assert!(
        out.status.success(),
        "bag_check.py failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON reply");
    assert_eq!(v["ok"], true, "{:#}", v["errors"]);
    let ticks = reference["ticks"].as_array().map_or(0, |t| t.len()) as u64;
    assert!(ticks > 30_000, "100 marathon strides are ~35 s at 1 kHz");
    for reader in ["rosbags", "mcap"] {
        assert_eq!(v["readers"][reader]["/gait_state"], ticks, "{reader}");
        assert_eq!(v["readers"][reader]["/gait_events"], 300, "{reader}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn leftovers(parent: &Path) -> Vec<String> {
    std::fs::read_dir(parent)
        .map(|d| {
            d.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn an_existing_directory_is_refused_and_left_alone() {
    let dir = scratch("exists");
    let bag = dir.join("old");
    std::fs::create_dir(&bag).expect("dir");
    std::fs::write(bag.join("keep.txt"), "mine").expect("file");
    let out = Command::new(env!("CARGO_BIN_EXE_quartic_gait"))
        .args(["simulate", "--strides", "2", "--bag"])
        .arg(&bag)
        .output()
        .expect("run");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("exists already"), "{err}");
    assert_eq!(leftovers(&bag), vec!["keep.txt".to_string()]);
    assert_eq!(leftovers(&dir), vec!["old".to_string()]);
    // A missing parent is a clear error too.
    let out = Command::new(env!("CARGO_BIN_EXE_quartic_gait"))
        .args(["simulate", "--strides", "2", "--bag"])
        .arg(dir.join("no/such/parent"))
        .output()
        .expect("run");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("parent directory"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_full_disk_leaves_no_bag() {
    let dir = scratch("full");
    let bag = dir.join("full");
    let spec = GaitBagSpec::new(RunningParams::marathon(), 5);
    let options = BagOptions {
        byte_limit: Some(200_000),
        ..BagOptions::default()
    };
    let err = record(&spec, &bag, options).expect_err("the byte limit must fail the bag");
    let msg = err.to_string();
    assert!(msg.contains("no bag was left behind"), "{msg}");
    assert!(
        matches!(
            err,
            quartic_gait::bag::gait::RecordError::Bag(BagError::Io { .. })
        ),
        "{err:?}"
    );
    assert!(!bag.exists());
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    // The same bag without the limit is complete.
    let s = record(&spec, &bag, BagOptions::default()).expect("bag");
    assert!(s.path.join("metadata.yaml").is_file());
    assert!(s.path.join("full_0.mcap").is_file());
    assert_eq!(leftovers(&dir), vec!["full".to_string()]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn simulate_needs_csv_or_bag() {
    let out = Command::new(env!("CARGO_BIN_EXE_quartic_gait"))
        .args(["simulate", "--strides", "2"])
        .output()
        .expect("run");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--csv"), "{err}");
}
