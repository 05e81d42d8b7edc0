//! Runs the Python DDS peer tests (`tests/peers/node_*.py`, Cyclone DDS + rosbags) against the
//! built `quartic_gait_node`, inside a private network namespace (`tests/netns_run.sh`).
//!
//! Python: `$QG_PYTHON`, else `.venv/bin/python`, with `cyclonedds`, `rosbags` and `pytest`
//! (see README). Without one the test prints SKIPPED and passes, unless `QG_REQUIRE_PEERS=1`.
#![cfg(feature = "ros")]

use std::process::Command;

#[test]
fn python_dds_peer_tests() {
    let root = env!("CARGO_MANIFEST_DIR");
    let python = std::env::var("QG_PYTHON").unwrap_or_else(|_| format!("{root}/.venv/bin/python"));
    let usable = Command::new(&python)
        .args(["-c", "import cyclonedds, rosbags, pytest"])
        .status()
        .is_ok_and(|s| s.success());
    if !usable {
        let msg = format!(
            "SKIPPED: {python} lacks cyclonedds/rosbags/pytest \
             (python3 -m venv .venv && .venv/bin/pip install cyclonedds rosbags pytest)"
        );
        assert!(
            std::env::var("QG_REQUIRE_PEERS").as_deref() != Ok("1"),
            "{msg}"
        );
        eprintln!("{msg}");
        return;
    }
    let files = [
        "node_topics.py",
        "node_commands.py",
        "node_bags.py",
        "node_params.py",
        "node_faults.py",
        "node_feedback.py",
        "node_steering.py",
        "node_threads.py",
    ];
    // Every wait inside is bounded; `timeout` bounds the whole run as well.
    let mut cmd = Command::new("timeout");
    cmd.args(["-k", "10", "900"])
        .arg(format!("{root}/tests/netns_run.sh"))
        .arg(&python)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
        .arg("--durations=5")
        .args(files.iter().map(|f| format!("{root}/tests/peers/{f}")))
        .env("QG_NODE_BIN", env!("CARGO_BIN_EXE_quartic_gait_node"))
        // tests/peers/ros holds node_checks.py, shared with the rclpy peers.
        .env(
            "PYTHONPATH",
            format!("{root}/tests/peers:{root}/tests/peers/ros"),
        )
        .current_dir(root);
    let status = cmd.status().expect("run tests/netns_run.sh");
    assert!(status.success(), "peer tests failed: {status}");
}
