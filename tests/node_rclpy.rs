//! Runs the real ROS 2 peer tests against the built `quartic_gait_node`, inside a private network
//! namespace (`tests/netns_run.sh`), on their own ROS domain (78):
//!
//! - `tests/peers/ros/test_*.py`: rclpy 7.1 on rcl and rmw_fastrtps_cpp (the ros-jazzy-* wheels
//!   from PyPI) with rosidl's generated types, ours from the colcon build of `.ci/ros_venv.sh`;
//! - `tests/peers/ros/cyclone_params.py`: the parameter services in rmw_cyclonedds_cpp's request
//!   layout, from the Cyclone DDS Python peer of `tests/node_peer.rs`.
//!
//! ROS venv: `$QG_ROS_PYTHON`, else `.venv-ros/bin/python`; colcon build: `$QG_ROS_BUILD`, else
//! `.venv-ros-build` (both made by `.ci/ros_venv.sh .venv-ros`). Cyclone venv: `$QG_PYTHON`,
//! else `.venv/bin/python`. Without them a test prints SKIPPED and passes, unless
//! `QG_REQUIRE_PEERS=1`.
//!
//! Tests marked `pending` (node behaviour issue 12 asks for, not implemented yet) run as
//! non-strict xfails; `QG_RUN_PENDING=1` makes them ordinary tests (see tests/peers/ros/conftest.py).
#![cfg(feature = "ros")]

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

/// One peer run at a time: the machine has two cores and the checks include rates.
static SERIAL: Mutex<()> = Mutex::new(());

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const DOMAIN: &str = "78";

fn skip_or_fail(msg: String) {
    assert!(
        std::env::var("QG_REQUIRE_PEERS").as_deref() != Ok("1"),
        "{msg}"
    );
    eprintln!("{msg}");
}

/// The colcon install dir's Python and library paths, with `extra` Python paths first.
fn ros_paths(install: &Path, extra: &[String]) -> (String, String) {
    let pkgs = ["quartic_gait", "tf2_msgs"];
    let mut py: Vec<String> = extra.to_vec();
    py.extend(pkgs.iter().map(|p| {
        install
            .join(p)
            .join("lib/python3.11/site-packages")
            .display()
            .to_string()
    }));
    let mut ld: Vec<String> = pkgs
        .iter()
        .map(|p| install.join(p).join("lib").display().to_string())
        .collect();
    if let Ok(old) = std::env::var("LD_LIBRARY_PATH") {
        ld.push(old);
    }
    (py.join(":"), ld.join(":"))
}

fn pytest(python: &str, files: &[String], pythonpath: &str, ld: Option<&str>) -> bool {
    // Every wait inside is bounded; `timeout` bounds the whole run as well.
    let mut cmd = Command::new("timeout");
    cmd.args(["-k", "10", "1200"])
        .arg(format!("{ROOT}/tests/netns_run.sh"))
        .arg(python)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider", "-rfEsxX"])
        // The slowest tests, to keep an eye on the suite's runtime on a loaded machine.
        .arg("--durations=5")
        .args(files)
        .env("QG_NODE_BIN", env!("CARGO_BIN_EXE_quartic_gait_node"))
        .env("QG_ROS_DOMAIN_ID", DOMAIN)
        .env("QG_DOMAIN_ID", DOMAIN)
        .env("PYTHONPATH", pythonpath)
        .env_remove("RMW_IMPLEMENTATION")
        .current_dir(ROOT);
    if let Some(ld) = ld {
        cmd.env("LD_LIBRARY_PATH", ld);
    }
    cmd.status().expect("run tests/netns_run.sh").success()
}

#[test]
fn rclpy_peer_tests() {
    let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let python =
        std::env::var("QG_ROS_PYTHON").unwrap_or_else(|_| format!("{ROOT}/.venv-ros/bin/python"));
    let build = PathBuf::from(
        std::env::var("QG_ROS_BUILD").unwrap_or_else(|_| format!("{ROOT}/.venv-ros-build")),
    );
    let install = build.join("install");
    let helpers = format!("{ROOT}/tests/peers/ros");
    let (pythonpath, ld) = ros_paths(&install, std::slice::from_ref(&helpers));
    let usable = Command::new(&python)
        .args([
            "-c",
            "import rclpy, pytest, quartic_gait.msg, tf2_msgs.msg, lifecycle_msgs.srv",
        ])
        .env("PYTHONPATH", &pythonpath)
        .env("LD_LIBRARY_PATH", &ld)
        .status()
        .is_ok_and(|s| s.success());
    if !usable {
        return skip_or_fail(format!(
            "SKIPPED: {python} cannot import rclpy and our colcon-built types from {} \
             (run .ci/ros_venv.sh .venv-ros; see docs/ros2-interop.md)",
            install.display()
        ));
    }
    let mut files: Vec<String> = std::fs::read_dir(&helpers)
        .expect("tests/peers/ros")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("test_") && n.ends_with(".py"))
        .map(|n| format!("{helpers}/{n}"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no tests/peers/ros/test_*.py");
    assert!(
        pytest(&python, &files, &pythonpath, Some(&ld)),
        "rclpy peer tests failed"
    );
}

#[test]
fn cyclone_parameter_service_tests() {
    let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let python = std::env::var("QG_PYTHON").unwrap_or_else(|_| format!("{ROOT}/.venv/bin/python"));
    let usable = Command::new(&python)
        .args(["-c", "import cyclonedds, pytest"])
        .status()
        .is_ok_and(|s| s.success());
    if !usable {
        return skip_or_fail(format!(
            "SKIPPED: {python} lacks cyclonedds/pytest \
             (python3 -m venv .venv && .venv/bin/pip install -r tests/peers/requirements-node.txt)"
        ));
    }
    let pythonpath = format!("{ROOT}/tests/peers:{ROOT}/tests/peers/ros");
    let files = [format!("{ROOT}/tests/peers/ros/cyclone_params.py")];
    assert!(
        pytest(&python, &files, &pythonpath, None),
        "Cyclone parameter-service tests failed"
    );
}
