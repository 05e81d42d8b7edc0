//! The MuJoCo monopods run on the built `quartic_gait_node` through ROS 2 (issue 13, phase 2;
//! issue 17 §3): shortened scenarios of `examples/anchor_mujoco/run_anchor.py`, impedance control
//! with `feedback: speed`, and the example's unit tests (`test_anchor.py`, pytest):
//! - the planar monopod: 36 s of sim time at the marathon gait, a `cmd_vel` step 5.46 → 5.0 m/s
//!   at 12 s, a 15 N·s push at the first apex after 24 s;
//! - the 3-D monopod (`--robot monopod3d`): 32 s at 5.0 m/s, one full circle at 0.5 rad/s (10 m)
//!   commanded with `angular.z`, a 15 N·s sideways push on the straight line after it, and bad
//!   Twists (a NaN speed, a yaw rate beyond the template's limit) that the node must reject or
//!   clip.
//!
//! The run is in lock-step on the node's `/clock` (the anchor owns simulated time and runs as
//! fast as both processes can go, `--realtime-factor 0`), so nothing here depends on how loaded
//! the machine is: no wall-clock timing is asserted. `run_anchor.py` puts the node and the
//! anchor in a private network namespace itself (`tests/netns_run.sh`), on ROS domain 79.
//!
//! ROS venv: `$QG_ROS_PYTHON`, else `.venv-ros/bin/python`, with rclpy (the ros-jazzy-* wheels of
//! `tests/peers/requirements-ros.txt`) and `examples/anchor_mujoco/requirements.txt` (mujoco,
//! numpy, scipy, matplotlib, pytest, rosbags); colcon build of our messages: `$QG_ROS_BUILD`,
//! else `.venv-ros-build`. Without them the tests print SKIPPED and pass, unless
//! `QG_REQUIRE_PEERS=1`.
#![cfg(feature = "ros")]

use std::path::PathBuf;
use std::process::Command;
use std::sync::Mutex;

/// One MuJoCo run at a time: the machine has two cores.
static SERIAL: Mutex<()> = Mutex::new(());

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const DOMAIN: &str = "79";
const EXAMPLE: &str = "examples/anchor_mujoco";

fn skip_or_fail(msg: String) {
    assert!(
        std::env::var("QG_REQUIRE_PEERS").as_deref() != Ok("1"),
        "{msg}"
    );
    eprintln!("{msg}");
}

struct RosEnv {
    python: String,
    build: PathBuf,
    pythonpath: String,
    ld_library_path: String,
}

/// The ROS venv and the colcon build, if they can run the anchor (else `None`, reported).
fn ros_env() -> Option<RosEnv> {
    let python =
        std::env::var("QG_ROS_PYTHON").unwrap_or_else(|_| format!("{ROOT}/.venv-ros/bin/python"));
    let build = PathBuf::from(
        std::env::var("QG_ROS_BUILD").unwrap_or_else(|_| format!("{ROOT}/.venv-ros-build")),
    );
    let inst = build.join("install/quartic_gait");
    let pythonpath = inst
        .join("lib/python3.11/site-packages")
        .display()
        .to_string();
    let mut ld = inst.join("lib").display().to_string();
    if let Ok(old) = std::env::var("LD_LIBRARY_PATH") {
        ld = format!("{ld}:{old}");
    }
    let usable = Command::new(&python)
        .args([
            "-c",
            "import rclpy, mujoco, numpy, scipy, pytest, quartic_gait.msg, nav_msgs.msg, rosgraph_msgs.msg",
        ])
        .env("PYTHONPATH", &pythonpath)
        .env("LD_LIBRARY_PATH", &ld)
        .status()
        .is_ok_and(|s| s.success());
    if !usable {
        skip_or_fail(format!(
            "SKIPPED: {python} cannot import rclpy, mujoco, numpy, scipy, pytest and our \
             colcon-built types from {} (.ci/ros_venv.sh .venv-ros, then \
             .venv-ros/bin/pip install -r {EXAMPLE}/requirements.txt)",
            inst.display()
        ));
        return None;
    }
    Some(RosEnv {
        python,
        build,
        pythonpath,
        ld_library_path: ld,
    })
}

#[test]
fn anchor_unit_tests() {
    let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let Some(env) = ros_env() else { return };
    let status = Command::new("timeout")
        .args(["-k", "10", "600"])
        .arg(&env.python)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider", "-rfEs"])
        .arg(format!("{ROOT}/{EXAMPLE}/test_anchor.py"))
        .env("PYTHONPATH", &env.pythonpath)
        .env("LD_LIBRARY_PATH", &env.ld_library_path)
        // The regulated-gait constants of offline_trial.py come from the CLI built with this test.
        .env("QUARTIC_GAIT_CLI", env!("CARGO_BIN_EXE_quartic_gait"))
        .current_dir(format!("{ROOT}/{EXAMPLE}"))
        .status()
        .expect("run pytest");
    assert!(status.success(), "test_anchor.py failed");
}

/// Seconds of sim time, the command step and the push of the shortened scenario.
const SIM_SECONDS: f64 = 36.0;
const STEP_T: f64 = 12.0;
const STEP_V: f64 = 5.0;
const PUSH_T: f64 = 24.0;

fn num(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing in {v}"))
}

/// Runs `run_anchor.py` with the scenario `args` (impedance, `feedback: speed`, lock-step, our
/// domain, the built node) for `sim_seconds`; asserts that it ran to the end without a fall and
/// returns its report. The scratch directory `dir` is the caller's to remove.
fn run_scenario(
    env: &RosEnv,
    dir: &std::path::Path,
    sim_seconds: f64,
    args: &[String],
) -> serde_json::Value {
    std::fs::create_dir_all(dir).expect("temp dir");
    let report = dir.join("report.json");
    let started = std::time::Instant::now();
    let status = Command::new("timeout")
        .args(["-k", "10", "1200"])
        .arg(&env.python)
        .arg(format!("{ROOT}/{EXAMPLE}/run_anchor.py"))
        .args(["--sim-seconds", &sim_seconds.to_string()])
        .args(["--control", "impedance", "--feedback", "speed"])
        .args(args)
        .args(["--realtime-factor", "0", "--domain-id", DOMAIN])
        .arg("--report")
        .arg(&report)
        .args(["--node-bin", env!("CARGO_BIN_EXE_quartic_gait_node")])
        .arg("--ros-build")
        .arg(&env.build)
        .env_remove("RMW_IMPLEMENTATION")
        .current_dir(ROOT)
        .status()
        .expect("run run_anchor.py");
    eprintln!(
        "run_anchor.py {args:?}: {:.1} s wall for {sim_seconds} s of sim time",
        started.elapsed().as_secs_f64()
    );
    let text = std::fs::read_to_string(&report)
        .unwrap_or_else(|e| panic!("no report {} ({e}); exit {status}", report.display()));
    let r: serde_json::Value = serde_json::from_str(&text).expect("report JSON");
    assert!(
        status.success(),
        "run_anchor.py exited {status}: {}",
        r["error"]
    );
    assert_eq!(
        r["fell"], false,
        "the robot fell: {} at {}",
        r["fall_reason"], r["fall_time"]
    );
    assert!(r["error"].is_null(), "{}", r["error"]);
    assert!(
        num(&r, "sim_seconds") >= sim_seconds - 0.01,
        "ran {} s",
        r["sim_seconds"]
    );
    r
}

#[test]
fn monopod_runs_on_the_node_through_ros2() {
    let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let Some(env) = ros_env() else { return };
    let dir = std::env::temp_dir().join(format!("qg_anchor_{}", std::process::id()));
    let args = [
        "--cmd-vel".to_string(),
        format!("{STEP_T}:{STEP_V}"),
        "--push".to_string(),
        format!("{PUSH_T}:15"),
    ];
    let r = run_scenario(&env, &dir, SIM_SECONDS, &args);

    let strides = r["strides"].as_array().expect("strides");
    assert!(strides.len() >= 90, "only {} strides", strides.len());
    let err = |s: &serde_json::Value| {
        (num(s, "apex_speed") - num(s, "commanded_speed")).abs() / num(s, "commanded_speed")
    };
    for s in strides {
        assert!(
            num(s, "pitch_max_deg") <= 15.0,
            "|pitch| {} deg at {} s",
            s["pitch_max_deg"],
            s["t_apex"]
        );
        for k in ["apex_speed", "period", "contact_time", "peak_leg_force"] {
            assert!(s["template"].get(k).is_some(), "template.{k} missing");
        }
    }
    // The speed step: within 2 % of the command within 25 strides, and it stays there until
    // the push (the strides out of the band are all among the first 25).
    let after: Vec<&serde_json::Value> = strides
        .iter()
        .filter(|s| num(s, "t_apex") >= STEP_T && num(s, "t_apex") < PUSH_T)
        .collect();
    assert!(after.len() > 25, "{} strides after the step", after.len());
    assert!(after.iter().all(|s| num(s, "commanded_speed") == STEP_V));
    let settled = after
        .iter()
        .rposition(|s| err(s) > 0.02)
        .map_or(0, |i| i + 1);
    assert!(
        settled <= 25,
        "apex speed still {:.2} % off the command {} strides after the step",
        100.0 * err(after[settled - 1]),
        settled
    );
    // The push was applied (it moved the speed by more than 1 %) and the speed is back within
    // 2 % within 30 strides, to the end.
    assert_eq!(
        r["parameters"]["scenario"]["pushes"]
            .as_array()
            .map(Vec::len),
        Some(1)
    );
    let tail: Vec<&serde_json::Value> = strides
        .iter()
        .filter(|s| num(s, "t_apex") >= PUSH_T)
        .collect();
    let largest = tail.iter().map(|s| err(s)).fold(0.0, f64::max);
    assert!(
        largest > 0.01,
        "the push did not move the speed ({:.2} %)",
        100.0 * largest
    );
    let back = tail
        .iter()
        .rposition(|s| err(s) > 0.02)
        .map_or(0, |i| i + 1);
    assert!(
        back <= 30 && back < tail.len(),
        "apex speed still {:.2} % off {} strides after the push",
        100.0 * largest,
        back
    );
    let last = strides.last().expect("a stride");
    assert!(
        err(last) <= 0.02,
        "last stride {:.2} % off",
        100.0 * err(last)
    );
    // The node never published a non-finite value and kept running.
    for (k, v) in r["outputs"]["non_finite"].as_object().expect("non_finite") {
        assert_eq!(v.as_u64(), Some(0), "non-finite values on {k}");
    }
    assert_eq!(r["node"]["alive_at_end"], true, "{}", r["node"]["log_tail"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The 3-D scenario: the turn from `TURN_T` for one circle, then straight; the push; bad Twists.
const SIM3_SECONDS: f64 = 32.0;
const TURN_T: f64 = 3.0;
const YAW_RATE: f64 = 0.5;
const PUSH3_T: f64 = 20.0;
const NAN_T: f64 = 17.0;
const LIMIT_T: f64 = 27.0;
/// The node's yaw-rate ramp (rad/s², `analysis::spatial::heading`): the circle of the ramped
/// command starts half the ramp's duration after the command.
const YAW_ACCEL: f64 = 0.5;

#[test]
fn monopod3d_turns_on_the_node_through_ros2() {
    let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let Some(env) = ros_env() else { return };
    let dir = std::env::temp_dir().join(format!("qg_anchor3d_{}", std::process::id()));
    let circle = 2.0 * std::f64::consts::PI / YAW_RATE;
    let end_turn = TURN_T + circle;
    let args: Vec<String> = [
        "--robot",
        "monopod3d",
        "--start-speed",
        "5.0",
        "--cmd-vel",
        "0:5.0",
        &format!("{TURN_T}:5.0:0:{YAW_RATE}"),
        &format!("{end_turn:.4}:5.0:0:0"),
        "--push",
        &format!("{PUSH3_T}:0:15"),
        "--bad-twist",
        &format!("{NAN_T}:nan:0.05"),
        &format!("{LIMIT_T}:limit:0.2"),
    ]
    .iter()
    .map(|a| a.to_string())
    .collect();
    let r = run_scenario(&env, &dir, SIM3_SECONDS, &args);
    let strides = r["strides"].as_array().expect("strides");
    assert!(strides.len() >= 100, "only {} strides", strides.len());
    for s in strides {
        for k in ["roll_max_deg", "pitch_max_deg"] {
            assert!(num(s, k) <= 15.0, "{k} {} at {} s", s[k], s["t_apex"]);
        }
    }

    // The circle of the ramped command: the robot's heading change over it within 2 % of the
    // ramped command's, the fitted radius within 5 % of v/ψ̇ (anchor_report3d.py).
    let segs = r["summary"]["segments"].as_array().expect("segments");
    let turn = segs
        .iter()
        .find(|s| num(s, "commanded_yaw_rate") == YAW_RATE)
        .expect("the turning segment");
    let circles = turn["circles_of_shaped_command"]
        .as_array()
        .expect("circles");
    assert_eq!(circles.len(), 1, "{circles:?}");
    let c = &circles[0];
    let rate = num(c, "yaw_rate");
    assert!(
        num(c, "yaw_rate_error").abs() <= 0.02,
        "mean yaw rate {rate} rad/s over the circle, the ramped command's {}",
        c["commanded_mean_yaw_rate"]
    );
    let radius = num(c, "radius");
    assert!(
        (radius / num(c, "commanded_radius") - 1.0).abs() <= 0.05,
        "radius {radius} m (command {} m)",
        c["commanded_radius"]
    );
    assert!(
        (num(c, "t_start") - (TURN_T + YAW_RATE / (2.0 * YAW_ACCEL))).abs() < 1e-9,
        "the circle's window starts at {}",
        c["t_start"]
    );

    // The sideways push: the heading back within 5° of the line held within 15 strides.
    let pushes = r["summary"]["pushes"].as_array().expect("pushes");
    assert_eq!(pushes.len(), 1);
    let p = &pushes[0];
    assert!(
        num(p, "max_heading_error_deg") > 0.5,
        "the push did not turn the robot ({} deg)",
        p["max_heading_error_deg"]
    );
    let back = p["strides_until_within_5deg"]
        .as_u64()
        .expect("heading back within 5 deg");
    assert!(back <= 15, "heading within 5 deg only after {back} strides");

    // Bad Twists: the NaN ones rejected, the out-of-limit ones clipped, both counted by the
    // node; nothing non-finite published, the node alive.
    let d = &r["node_diagnostics"];
    let count = |k: &str| -> u64 {
        d[k].as_str()
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{k} missing in {d}"))
    };
    let sent = &r["bad_twists"]["sent"];
    assert!(sent["nan"].as_u64().unwrap_or(0) >= 1 && sent["limit"].as_u64().unwrap_or(0) >= 1);
    assert!(
        count("rejected_commands") >= sent["nan"].as_u64().unwrap(),
        "rejected_commands {} for {} NaN Twists",
        count("rejected_commands"),
        sent["nan"]
    );
    assert!(
        count("clipped_commands") >= sent["limit"].as_u64().unwrap(),
        "clipped_commands {} for {} out-of-limit Twists",
        count("clipped_commands"),
        sent["limit"]
    );
    for (k, v) in r["outputs"]["non_finite"].as_object().expect("non_finite") {
        assert_eq!(v.as_u64(), Some(0), "non-finite values on {k}");
    }
    assert_eq!(r["node"]["alive_at_end"], true, "{}", r["node"]["log_tail"]);
    let _ = std::fs::remove_dir_all(&dir);
}
