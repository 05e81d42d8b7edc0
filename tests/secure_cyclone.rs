//! The node on SROS2 against an independent secure DDS implementation: Debian's Cyclone DDS
//! 0.10 with its builtin security plugins (PKI-DH, Access-Permissions, AES-GCM-GMAC), as a
//! small C peer (`tests/peers/secure_cyclone/secure_peer.c`, built here with `idlc` and `cc`
//! against `cyclonedds-dev`). In a private network namespace (`tests/netns_run.sh`, domain 67),
//! with a keystore made by `quartic_gait security` and SROS2's default governance (discovery and
//! liveliness ENCRYPT, RTPS SIGN, every topic ENCRYPT):
//!
//! - authorized Cyclone peers decode `leg_force`, `gait_events` and `gait_state`, and their
//!   `cmd_vel` changes the node's commanded speed (read back from `gait_state`). Two identities
//!   are used because the participant GUID, derived from the certificate subject (DDS Security
//!   1.1 §9.3.3), decides who begins the handshake: with `/quartic_gait_commander` the node
//!   sends the handshake request, with `/quartic_gait_driver` Cyclone does (checked in Cyclone's
//!   trace). Each identity runs the whole exchange `RUNS` times, each a fresh handshake;
//! - a Cyclone peer with a certificate of another CA, and one without a `cmd_vel` publish grant
//!   (`/quartic_gait_observer`), are refused: no `leg_force` for the first, no `cmd_vel` writer
//!   for the second (Cyclone's access control refuses to create it), and the commanded speed
//!   stays the authorized one.
//!
//! Skips with a printed reason when `cyclonedds-dev`, `cyclonedds-tools` (`idlc`) or `cc` are
//! missing, unless `QG_REQUIRE_PEERS=1` (`.ci/run` installs them). Every wait is bounded, every
//! process started is stopped. The RustDDS side needs the vendored patch (vendor/rustdds/README.md).
#![cfg(feature = "security")]

#[path = "common/secure.rs"]
mod secure;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use secure::*;

const DOMAIN: u16 = 67;
const ROOT: &str = env!("CARGO_MANIFEST_DIR");
/// Fresh secure Cyclone participants per authorized identity.
const RUNS: usize = 3;
/// How long one Cyclone peer runs (handshake, discovery, data both ways).
const PEER_SECONDS: u32 = 12;

fn skip_or_fail(msg: &str) {
    assert!(
        std::env::var("QG_REQUIRE_PEERS").as_deref() != Ok("1"),
        "{msg}"
    );
    eprintln!("SKIPPED: {msg}");
}

fn on_path(tool: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// Why the Cyclone peer cannot be built here, if it cannot.
fn missing_prerequisite() -> Option<String> {
    if !Path::new("/usr/include/dds/dds.h").exists() {
        return Some("no Cyclone DDS headers (apt-get install cyclonedds-dev)".into());
    }
    if !on_path("idlc") {
        return Some("no idlc (apt-get install cyclonedds-tools)".into());
    }
    if !on_path("cc") {
        return Some("no C compiler cc".into());
    }
    if !on_path("ip") {
        return Some("no ip(8) for the private network namespace".into());
    }
    None
}

#[test]
fn secure_cyclone() {
    if let Some(why) = missing_prerequisite() {
        skip_or_fail(&format!("secure Cyclone DDS peer: {why}"));
        return;
    }
    run_in_namespace("secure_cyclone_in_namespace");
}

/// `idlc` + `cc`: the peer binary in `dir`.
fn build_peer(dir: &Path) -> PathBuf {
    let src = Path::new(ROOT).join("tests/peers/secure_cyclone");
    let out = Command::new("idlc")
        .arg(src.join("ros_types.idl"))
        .current_dir(dir)
        .output()
        .expect("idlc");
    assert!(
        out.status.success(),
        "idlc: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let exe = dir.join("secure_peer");
    let out = Command::new("cc")
        .args(["-O1", "-Wall", "-I"])
        .arg(dir)
        .arg("-o")
        .arg(&exe)
        .arg(src.join("secure_peer.c"))
        .arg(dir.join("ros_types.c"))
        .arg("-lddsc")
        .output()
        .expect("cc");
    assert!(
        out.status.success(),
        "cc: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    exe
}

/// Cyclone's configuration for one enclave (SROS2 file names), loopback only, with a trace of
/// the `trace` category (it holds the handshake state machine; large, so only its handshake
/// lines are kept).
fn cyclone_uri(enclave: &Path, trace: &Path) -> String {
    let out = Command::new(Path::new(ROOT).join("tests/peers/secure_cyclone/cyclone_config.sh"))
        .arg(enclave)
        .arg(trace)
        .env("TRACE_CATEGORY", "trace")
        .output()
        .expect("cyclone_config.sh");
    assert!(out.status.success());
    String::from_utf8(out.stdout).unwrap()
}

/// What a Cyclone peer saw (its RESULT line and the rest).
#[derive(Debug, Default)]
struct PeerResult {
    leg_force: u64,
    gait_events: u64,
    gait_state: u64,
    last_speed: f64,
    cmd_vel_sent: u64,
    cmd_vel_writer: bool,
    nogrant: Vec<String>,
    /// Who began the handshake, from Cyclone's trace: "cyclone", "node" or "?".
    initiator: &'static str,
}

fn field(line: &str, key: &str) -> f64 {
    line.split_whitespace()
        .find_map(|kv| kv.strip_prefix(&format!("{key}=")))
        .and_then(|v| v.parse().ok())
        .unwrap_or(f64::NAN)
}

/// Runs the peer for `PEER_SECONDS` in `enclave`, publishing `cmd_vel` = `speed`.
fn run_peer(run: &mut Run, exe: &Path, enclave: &Path, speed: f64, tag: &str) -> PeerResult {
    let trace = run.dir.join(format!("{tag}.trace"));
    let out = run.dir.join(format!("{tag}.out"));
    let child = Command::new("timeout")
        .args(["-k", "5", &(PEER_SECONDS + 30).to_string()])
        .arg(exe)
        .args([
            "ros",
            &DOMAIN.to_string(),
            &PEER_SECONDS.to_string(),
            &speed.to_string(),
        ])
        .env("CYCLONEDDS_URI", cyclone_uri(enclave, &trace))
        .stdin(Stdio::null())
        .stdout(fs::File::create(&out).unwrap())
        .stderr(Stdio::null())
        .spawn()
        .expect("secure_peer");
    run.peers.push(child);
    let mut child = run.peers.pop().unwrap();
    let code = wait_exit(
        &mut child,
        Duration::from_secs(u64::from(PEER_SECONDS) + 40),
    );
    let text = read(&out);
    assert_eq!(code, Some(0), "Cyclone peer {tag} exit: {text}");
    let line = text
        .lines()
        .find(|l| l.starts_with("RESULT "))
        .unwrap_or_else(|| panic!("no RESULT from {tag}: {text}"));
    // Keep the handshake lines of Cyclone's trace (tens of MB at 1 kHz), for the record.
    let t: String = read(&trace)
        .lines()
        .filter(|l| l.contains("handshake") || l.contains("FSM: validate_remote"))
        .map(|l| format!("{l}\n"))
        .collect();
    let _ = fs::remove_file(&trace);
    fs::write(run.dir.join(format!("{tag}.handshake")), &t).unwrap();
    PeerResult {
        leg_force: field(line, "received1") as u64,
        gait_events: field(line, "received2") as u64,
        gait_state: field(line, "received3") as u64,
        last_speed: field(line, "last_speed"),
        cmd_vel_sent: field(line, "sent") as u64,
        cmd_vel_writer: !text.contains("NOGRANT writer rt/cmd_vel")
            && !text.contains("NOGRANT topic rt/cmd_vel"),
        nogrant: text
            .lines()
            .filter(|l| l.starts_with("NOGRANT"))
            .map(String::from)
            .collect(),
        initiator: if t.contains("begin_handshake_request") {
            "cyclone"
        } else if t.contains("begin_handshake_reply") {
            "node"
        } else {
            "?"
        },
    }
}

struct Run {
    dir: PathBuf,
    node: Option<Child>,
    peers: Vec<Child>,
}

impl Drop for Run {
    fn drop(&mut self) {
        for c in self.peers.iter_mut().chain(self.node.as_mut()) {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

/// The shipped policy with the commander's grants also under `path` (a second authorized
/// identity, whose GUID sorts on the other side of the node's).
fn policy_with_commander_as(dir: &Path, path: &str) -> PathBuf {
    let text = read(&policy()).replace(
        "<enclave path=\"/quartic_gait_commander\">",
        &format!("<enclave path=\"{path}\">"),
    );
    let p = dir.join("policy_driver.xml");
    fs::write(&p, text).unwrap();
    p
}

#[test]
#[ignore = "run inside a private network namespace by `secure_cyclone`"]
fn secure_cyclone_in_namespace() {
    let dir = scratch("cyclone");
    let exe = build_peer(&dir);
    let ks = dir.join("ks");
    keystore(
        &ks,
        DOMAIN,
        &[
            "/quartic_gait_node",
            "/quartic_gait_commander",
            "/quartic_gait_observer",
        ],
    );
    let driver_policy = policy_with_commander_as(&dir, "/quartic_gait_driver");
    let k = ks.to_str().unwrap();
    security_cli(&["create-enclave", k, "/quartic_gait_driver"], DOMAIN);
    security_cli(
        &[
            "create-permission",
            k,
            "/quartic_gait_driver",
            driver_policy.to_str().unwrap(),
        ],
        DOMAIN,
    );
    let other = dir.join("other");
    keystore(&other, DOMAIN, &["/quartic_gait_commander"]);
    let enclave = |k: &Path, e: &str| k.join("enclaves").join(e);

    let mut run = Run {
        dir: dir.clone(),
        node: None,
        peers: Vec::new(),
    };
    let log = dir.join("node.log");
    let mut c = node_command(DOMAIN, &[], &log);
    c.env("ROS_SECURITY_ENABLE", "true")
        .env("ROS_SECURITY_STRATEGY", "Enforce")
        .env("ROS_SECURITY_KEYSTORE", k);
    run.node = Some(c.spawn().unwrap());
    assert!(
        wait_for(Duration::from_secs(60), || read(&log)
            .contains("enclave /quartic_gait_node in force")),
        "the node did not say its enclave: {}",
        read(&log)
    );

    // Authorized: both handshake directions, RUNS fresh participants each; every run commands
    // a speed of its own, so each run's effect is its own.
    let mut speeds = [4.9, 5.0, 5.1, 5.2, 5.3, 5.4].into_iter();
    let mut last_authorized = f64::NAN;
    let mut initiators = Vec::new();
    for name in ["quartic_gait_commander", "quartic_gait_driver"] {
        for i in 0..RUNS {
            let speed = speeds.next().unwrap();
            let r = run_peer(
                &mut run,
                &exe,
                &enclave(&ks, name),
                speed,
                &format!("{name}_{i}"),
            );
            eprintln!("authorized {name} run {i}: {r:?}");
            assert!(
                r.leg_force > 0,
                "{name} run {i}: no leg_force decoded: {r:?}"
            );
            assert!(
                r.gait_events > 0,
                "{name} run {i}: no gait_events decoded: {r:?}"
            );
            assert!(
                r.gait_state > 0,
                "{name} run {i}: no gait_state decoded: {r:?}"
            );
            assert!(
                r.cmd_vel_sent > 0,
                "{name} run {i}: cmd_vel never matched: {r:?}"
            );
            assert!(
                (r.last_speed - speed).abs() < 1e-6,
                "{name} run {i}: its cmd_vel did not change the commanded speed: {r:?}"
            );
            initiators.push(r.initiator);
            last_authorized = speed;
        }
    }
    eprintln!("handshake initiators: {initiators:?}");
    assert!(
        initiators.contains(&"cyclone") && initiators.contains(&"node"),
        "both handshake directions expected: {initiators:?}"
    );

    // Another CA: the handshake fails, nothing is decoded, its cmd_vel has no effect.
    let r = run_peer(
        &mut run,
        &exe,
        &enclave(&other, "quartic_gait_commander"),
        3.3,
        "other_ca",
    );
    eprintln!("other CA: {r:?}");
    assert_eq!(
        r.leg_force + r.gait_state + r.gait_events,
        0,
        "other CA decoded data: {r:?}"
    );
    assert_eq!(r.cmd_vel_sent, 0, "other CA's cmd_vel matched: {r:?}");

    // No cmd_vel grant: Cyclone's access control refuses the writer; it may read.
    let r = run_peer(
        &mut run,
        &exe,
        &enclave(&ks, "quartic_gait_observer"),
        3.1,
        "observer",
    );
    eprintln!("observer: {r:?}");
    assert!(
        !r.cmd_vel_writer,
        "observer got a cmd_vel writer: {r:?} ({:?})",
        r.nogrant
    );
    assert!(
        (r.last_speed - last_authorized).abs() < 1e-6,
        "the commanded speed moved without an authorized cmd_vel: {r:?}"
    );

    let mut node = run.node.take().unwrap();
    let code = interrupt(&mut node);
    let text = read(&log);
    assert_eq!(code, Some(0), "node exit: {text}");
    let summary = text
        .lines()
        .find_map(|l| l.strip_prefix("QG_SUMMARY "))
        .and_then(|j| serde_json::from_str::<serde_json::Value>(j).ok())
        .unwrap_or_default();
    assert_eq!(summary["contiguous"], true, "the node's ticks: {summary}");
}
