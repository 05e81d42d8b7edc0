//! The 3-D MuJoCo monopod on the 3-D template, offline (issue 17 §3, first phase):
//! `examples/anchor_mujoco/test_anchor3d.py` (pytest) checks the robot model, that the Python 3-D
//! template's planar case is the planar template's stride, and a shortened scenario — 32 s of
//! sim time at 5.0 m/s with one circle at 0.5 rad/s and one 15 N·s push — asserting no fall,
//! the tilt bound, the circle's yaw rate within 2 % and radius within 5 %, and the recovery
//! within 5° in 15 strides. Simulated time only: nothing depends on the machine's load.
//!
//! Python: `$QG_ROS_PYTHON`, else `.venv-ros/bin/python`, with
//! `examples/anchor_mujoco/requirements.txt` (mujoco, numpy, scipy, matplotlib, pytest). Without
//! it the test prints SKIPPED and passes, unless `QG_REQUIRE_PEERS=1`.

use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const EXAMPLE: &str = "examples/anchor_mujoco";

#[test]
fn monopod3d_runs_circles_and_recovers_offline() {
    let python =
        std::env::var("QG_ROS_PYTHON").unwrap_or_else(|_| format!("{ROOT}/.venv-ros/bin/python"));
    let usable = Command::new(&python)
        .args(["-c", "import mujoco, numpy, scipy, pytest"])
        .status()
        .is_ok_and(|s| s.success());
    if !usable {
        let msg = format!("SKIPPED: {python} cannot import mujoco, numpy, scipy and pytest");
        assert!(
            std::env::var("QG_REQUIRE_PEERS").as_deref() != Ok("1"),
            "{msg}"
        );
        eprintln!("{msg}");
        return;
    }
    let status = Command::new("timeout")
        .args(["-k", "10", "900"])
        .arg(&python)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider", "-rfEs"])
        .arg(format!("{ROOT}/{EXAMPLE}/test_anchor3d.py"))
        .env("QUARTIC_GAIT_CLI", env!("CARGO_BIN_EXE_quartic_gait"))
        .current_dir(format!("{ROOT}/{EXAMPLE}"))
        .status()
        .expect("run pytest");
    assert!(status.success(), "test_anchor3d.py failed");
}
