//! `quartic_gait_node`: the quartic running template as a ROS 2 node.
//!
//! `quartic_gait_node [--ros-args -p name:=value --params-file FILE -r from:=to --log-level L]`;
//! `ROS_DOMAIN_ID`, `ROS_LOCALHOST_ONLY=1`, `ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`.
//! Exit codes: 0 after SIGINT/SIGTERM, 2 for a bad configuration, 1 for DDS or OS failures.

use std::process::ExitCode;

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    match quartic_gait::node::run(&argv) {
        Ok(summary) => {
            if let Ok(json) = serde_json::to_string(&summary) {
                eprintln!("QG_SUMMARY {json}");
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("quartic_gait_node: error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
