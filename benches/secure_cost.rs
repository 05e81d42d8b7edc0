//! What SROS2 costs the node at 1 kHz: the node secured (Enforce, SROS2's default governance:
//! every topic encrypted, discovery and liveliness encrypted, RTPS signed) against the same
//! node unsecured, in the same run, each with one RustDDS peer reading `leg_force` and
//! `gait_state` (the peer secured by the commander's enclave for the secure node).
//!
//!   cargo bench --bench secure_cost [-- ROUNDS [SECONDS]]     (default 3 rounds of 10 s)
//!
//! Rounds alternate secure and unsecured so that the machine's drift falls on both. Per run it
//! prints the node's CPU (% of one core, all threads, from /proc over the window), the samples
//! the peer read, and the node's own timing from its QG_SUMMARY (wake-up p99 and max, compute
//! p99, mean rate). Everything runs in a private network namespace (`tests/netns_run.sh`) on
//! domain 62; every process started is stopped. A figure for docs/security.md, never a test.

#[path = "../tests/common/secure.rs"]
mod secure;

use std::process::Command;
use std::time::{Duration, Instant};

use quartic_gait::ros::msg::geometry_msgs::WrenchStamped;
use quartic_gait::ros::msg::quartic_gait::GaitState;
use quartic_gait::telemetry::topics;
use secure::*;

const DOMAIN: u16 = 62;

struct Figures {
    cpu: f64,
    samples: usize,
    summary: serde_json::Value,
}

/// One run: the node (secured with `keystore`, or not), a peer, `secs` of measurement.
fn run(keystore: Option<&std::path::Path>, secs: u64, log: &std::path::Path) -> Figures {
    let mut c = node_command(DOMAIN, &[], log);
    if let Some(ks) = keystore {
        c.env("ROS_SECURITY_ENABLE", "true")
            .env("ROS_SECURITY_STRATEGY", "Enforce")
            .env("ROS_SECURITY_KEYSTORE", ks);
    }
    let mut node = c.spawn().expect("start the node");
    let enclave = keystore.map(|ks| ks.join("enclaves/quartic_gait_commander"));
    let mut peer = Peer::new(DOMAIN, "quartic_gait_commander", enclave.as_deref())
        .expect("the peer's participant");
    let lf = peer
        .sub(&topics::LEG_FORCE, "geometry_msgs", "WrenchStamped")
        .expect("leg_force reader");
    let gs = peer
        .sub(&topics::GAIT_STATE, "quartic_gait", "GaitState")
        .expect("gait_state reader");
    // Matched and flowing before the window starts (bounded).
    let mut n = 0;
    let flowing = wait_for(Duration::from_secs(90), || {
        n += drain::<GaitState>(&gs).1;
        n >= 200
    });
    let (c0, t0) = (cpu_seconds(node.id()), Instant::now());
    let mut samples = 0;
    while flowing && t0.elapsed() < Duration::from_secs(secs) {
        samples += drain::<WrenchStamped>(&lf).1 + drain::<GaitState>(&gs).1;
        std::thread::sleep(Duration::from_millis(20));
    }
    let cpu = (cpu_seconds(node.id()) - c0) / t0.elapsed().as_secs_f64();
    drop((lf, gs, peer));
    let _ = interrupt(&mut node);
    let text = read(log);
    let summary = text
        .lines()
        .find_map(|l| l.strip_prefix("QG_SUMMARY "))
        .and_then(|j| serde_json::from_str(j).ok())
        .unwrap_or(serde_json::Value::Null);
    if !flowing {
        eprintln!("secure_cost: the peer got no gait_state within 90 s: {text}");
    }
    Figures {
        cpu,
        samples,
        summary,
    }
}

fn field(s: &serde_json::Value, k: &str) -> f64 {
    s[k].as_f64().unwrap_or(f64::NAN)
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    if std::env::var("QG_IN_NETNS").as_deref() != Ok("1") {
        let root = env!("CARGO_MANIFEST_DIR");
        let status = Command::new(format!("{root}/tests/netns_run.sh"))
            .arg(std::env::current_exe().unwrap())
            .args(&args)
            .env("QG_IN_NETNS", "1")
            .status()
            .expect("tests/netns_run.sh");
        std::process::exit(status.code().unwrap_or(1));
    }
    let rounds: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(3);
    let secs: u64 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(10);
    let dir = scratch("bench");
    let ks = dir.join("keystore");
    keystore(
        &ks,
        DOMAIN,
        &["/quartic_gait_node", "/quartic_gait_commander"],
    );
    let mut ratios = Vec::new();
    for r in 1..=rounds {
        let mut cpu = [0.0; 2];
        for (i, secured) in [true, false].into_iter().enumerate() {
            let tag = if secured { "secure" } else { "unsecured" };
            let f = run(
                secured.then_some(ks.as_path()),
                secs,
                &dir.join(format!("{tag}_{r}.log")),
            );
            cpu[i] = f.cpu;
            println!(
                "round {r} {tag:>9}: node CPU {:5.1} % of one core; peer read {} samples in {secs} s; \
                 wake p99 {:.1} us max {:.1} us, compute p99 {:.2} us, mean rate {:.3} Hz",
                100.0 * f.cpu,
                f.samples,
                field(&f.summary, "wake_p99_us"),
                field(&f.summary, "wake_max_us"),
                field(&f.summary, "compute_p99_us"),
                field(&f.summary, "mean_rate_hz"),
            );
        }
        ratios.push(cpu[0] / cpu[1]);
    }
    println!(
        "secure / unsecured node CPU: {}",
        ratios
            .iter()
            .map(|r| format!("{r:.2}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = std::fs::remove_dir_all(&dir);
}
