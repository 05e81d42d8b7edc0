//! The node on SROS2 against RustDDS peers (ros2-client with security), in a private network
//! namespace (`tests/netns_run.sh`, domain 61): with a keystore made by `quartic_gait security`,
//!
//! - the node starts secured (Enforce) and says which enclave is in force;
//! - an authorized peer (`/quartic_gait_commander`) receives `leg_force` and `gait_state`, and
//!   its `cmd_vel` changes the commanded speed;
//! - a peer with a certificate of another CA, a peer without a `cmd_vel` publish grant
//!   (`/quartic_gait_observer`: RustDDS refuses it the writer; and again with a governance of
//!   its own that lifts its write check, so that it does publish) and an unsecured peer get no
//!   `leg_force` (the first and last) and their `cmd_vel` has no effect: the commanded speed
//!   stays the authorized one, and the node's tick stream stays contiguous;
//! - on the wire (tcpdump on the namespace's loopback) the secure run carries no plaintext
//!   `gait_state`: the bytes of a distinctive `gravity` value are in no packet, while they are in
//!   an unsecured run's packets;
//! - `ROS_SECURITY_STRATEGY` unset (Permissive) with an unusable enclave: the node runs
//!   unsecured after one warning; without `ROS_SECURITY_ENABLE` nothing changes.
//!
//! Every wait is bounded; every process started is stopped. The netns part is the ignored test
//! `secure_graph_in_namespace`, run by `secure_graph` through `netns_run.sh`.
#![cfg(feature = "security")]

#[path = "common/secure.rs"]
mod secure;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use quartic_gait::ros::msg::geometry_msgs::{Twist, Vector3, WrenchStamped};
use quartic_gait::ros::msg::quartic_gait::GaitState;
use quartic_gait::telemetry::topics;
use secure::*;

const DOMAIN: u16 = 61;
/// A `gravity` no other field carries: its 8 bytes mark a plaintext `gait_state` on the wire.
const GRAVITY: f64 = 9.812_345_678_9;
const AUTHORIZED_SPEED: f64 = 5.3;
const ROGUE_SPEED: f64 = 4.9;

#[test]
fn secure_graph() {
    run_in_namespace("secure_graph_in_namespace");
}

fn twist(speed: f64) -> Twist {
    Twist {
        linear: Vector3 {
            x: speed,
            y: 0.0,
            z: 0.0,
        },
        angular: Vector3::default(),
    }
}

/// A running tcpdump; killed when dropped (a failing assertion must not leave it running).
struct Capture(Child);

impl Drop for Capture {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// tcpdump on the namespace's loopback into `file` (UDP only), started before the node.
/// `-Z root`: it writes the file in our scratch directory without dropping privileges.
fn capture(file: &Path, log: &Path) -> Capture {
    let mut c = Command::new("tcpdump")
        .args(["-i", "lo", "-U", "-n", "-Z", "root", "-w"])
        .arg(file)
        .arg("udp")
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(log).unwrap())
        .spawn()
        .expect("tcpdump (apt-get install tcpdump)");
    let started = wait_for(Duration::from_secs(20), || {
        read(log).contains("listening on")
    });
    if !started {
        let _ = c.kill();
        panic!("tcpdump did not start: {}", read(log));
    }
    Capture(c)
}

/// SIGTERM (tcpdump flushes its file), a bounded wait, then the drop kills it if need be.
fn stop_capture(mut c: Capture) {
    let _ = Command::new("kill")
        .args(["-TERM", &c.0.id().to_string()])
        .status();
    if wait_exit(&mut c.0, Duration::from_secs(20)).is_none() {
        eprintln!("tcpdump killed");
    }
}

fn contains(hay: &[u8], needle: &[u8]) -> bool {
    hay.windows(needle.len()).any(|w| w == needle)
}

fn summary(log: &str) -> serde_json::Value {
    log.lines()
        .find_map(|l| l.strip_prefix("QG_SUMMARY "))
        .and_then(|j| serde_json::from_str(j).ok())
        .unwrap_or(serde_json::Value::Null)
}

struct Run {
    dir: PathBuf,
    children: Vec<Child>,
}

impl Drop for Run {
    fn drop(&mut self) {
        for c in &mut self.children {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

fn start_node(run: &mut Run, tag: &str, secure_env: &[(&str, &str)]) -> PathBuf {
    let log = run.dir.join(format!("{tag}.log"));
    let gravity = format!("gravity:={GRAVITY}");
    let mut c = node_command(DOMAIN, &["--ros-args", "-p", &gravity], &log);
    for (k, v) in secure_env {
        c.env(k, v);
    }
    run.children.push(c.spawn().unwrap());
    log
}

fn stop_node(run: &mut Run, log: &Path) -> serde_json::Value {
    let mut child = run.children.pop().unwrap();
    let code = interrupt(&mut child);
    let text = read(log);
    assert_eq!(code, Some(0), "node exit: {text}");
    summary(&text)
}

/// The unauthorized peer `name`: publishes `cmd_vel` = ROGUE_SPEED for a few seconds and counts
/// the `leg_force` samples it gets. (`cmd_vel` writer created?, samples).
fn rogue(name: &str, enclave: Option<&Path>) -> (Result<(), String>, usize) {
    let mut p = match Peer::new(DOMAIN, name, enclave) {
        Ok(p) => p,
        Err(e) => return (Err(e), 0),
    };
    let lf = p.sub(&topics::LEG_FORCE, "geometry_msgs", "WrenchStamped");
    let pubr = p.publisher(&topics::CMD_VEL, "geometry_msgs", "Twist");
    let end = Instant::now() + Duration::from_secs(8);
    let mut got = 0;
    while Instant::now() < end {
        if let Ok(w) = &pubr {
            let _ = w.publish(twist(ROGUE_SPEED));
        }
        if let Ok(s) = &lf {
            got += drain::<WrenchStamped>(s).1;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    (pubr.map(|_| ()), got)
}

/// A copy of the observer's enclave whose governance has a first topic rule for `rt/cmd_vel`
/// without write access control (DDS Security §9.4.1.2.5), signed by the keystore's CA.
fn lax_observer(ks: &Path, dir: &Path) -> PathBuf {
    use quartic_gait::security::{keystore, pki};
    let src = ks.join("enclaves/quartic_gait_observer");
    std::fs::create_dir_all(dir).unwrap();
    for f in quartic_gait::security::check::ENCLAVE_FILES {
        std::fs::copy(src.join(f), dir.join(f)).unwrap();
    }
    let rule = "<topic_rule>\n          <topic_expression>rt/cmd_vel</topic_expression>\n          \
        <enable_discovery_protection>true</enable_discovery_protection>\n          \
        <enable_liveliness_protection>true</enable_liveliness_protection>\n          \
        <enable_read_access_control>true</enable_read_access_control>\n          \
        <enable_write_access_control>false</enable_write_access_control>\n          \
        <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n          \
        <data_protection_kind>ENCRYPT</data_protection_kind>\n        </topic_rule>\n        <topic_rule>";
    let gov = keystore::governance_xml(DOMAIN).replacen("<topic_rule>", rule, 1);
    let pem = |f: &str| std::fs::read(ks.join(f)).unwrap();
    let ca = openssl::x509::X509::from_pem(&pem("public/ca.cert.pem")).unwrap();
    let key = openssl::pkey::PKey::private_key_from_pem(&pem("private/ca.key.pem")).unwrap();
    std::fs::write(
        dir.join("governance.p7s"),
        pki::smime_sign(&ca, &key, gov.as_bytes()).unwrap(),
    )
    .unwrap();
    dir.to_path_buf()
}

#[test]
#[ignore = "run inside a private network namespace by `secure_graph`"]
fn secure_graph_in_namespace() {
    let dir = scratch("graph");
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
    let other = dir.join("other");
    keystore(&other, DOMAIN, &["/quartic_gait_commander"]);
    let enclave = |k: &Path, e: &str| k.join("enclaves").join(e);
    let mut run = Run {
        dir: dir.clone(),
        children: Vec::new(),
    };
    let marker = GRAVITY.to_le_bytes();

    // Secure run, captured.
    let pcap_secure = dir.join("secure.pcap");
    let cap = capture(&pcap_secure, &dir.join("tcpdump_secure.log"));
    let ks_s = ks.to_str().unwrap().to_string();
    let log = start_node(
        &mut run,
        "secure",
        &[
            ("ROS_SECURITY_ENABLE", "true"),
            ("ROS_SECURITY_STRATEGY", "Enforce"),
            ("ROS_SECURITY_KEYSTORE", &ks_s),
        ],
    );
    assert!(
        wait_for(Duration::from_secs(60), || read(&log)
            .contains("enclave /quartic_gait_node in force")),
        "the node did not say its enclave: {}",
        read(&log)
    );
    let mut cmd = Peer::new(
        DOMAIN,
        "quartic_gait_commander",
        Some(&enclave(&ks, "quartic_gait_commander")),
    )
    .unwrap();
    let lf = cmd
        .sub(&topics::LEG_FORCE, "geometry_msgs", "WrenchStamped")
        .unwrap();
    let gs = cmd
        .sub(&topics::GAIT_STATE, "quartic_gait", "GaitState")
        .unwrap();
    let vel = cmd
        .publisher(&topics::CMD_VEL, "geometry_msgs", "Twist")
        .unwrap();
    let t0 = Instant::now();
    let mut leg_force = 0;
    let mut state: Option<GaitState> = None;
    let flowing = wait_for(Duration::from_secs(90), || {
        leg_force += drain::<WrenchStamped>(&lf).1;
        if let (Some(s), _) = drain(&gs) {
            state = Some(s);
        }
        leg_force > 0 && state.is_some()
    });
    assert!(
        flowing,
        "authorized peer got {leg_force} leg_force, state {state:?}: {}",
        read(&log)
    );
    let matched_s = t0.elapsed().as_secs_f64();
    let before = state.clone().unwrap();
    assert_eq!(before.gravity, GRAVITY);
    let commanded = wait_for(Duration::from_secs(60), || {
        let _ = vel.publish(twist(AUTHORIZED_SPEED));
        if let (Some(s), _) = drain(&gs) {
            state = Some(s);
        }
        state
            .as_ref()
            .is_some_and(|s| s.commanded_speed == AUTHORIZED_SPEED)
    });
    assert!(
        commanded,
        "cmd_vel of the authorized peer had no effect: {state:?}"
    );
    eprintln!(
        "authorized: first leg_force and gait_state {matched_s:.1} s after the peer started; commanded speed {} -> {}",
        before.commanded_speed, AUTHORIZED_SPEED
    );

    let (w, got) = rogue(
        "quartic_gait_commander",
        Some(&enclave(&other, "quartic_gait_commander")),
    );
    eprintln!("other CA: cmd_vel writer {w:?}, leg_force samples {got}");
    assert_eq!(got, 0, "a peer of another CA got leg_force");
    let (w, got) = rogue(
        "quartic_gait_observer",
        Some(&enclave(&ks, "quartic_gait_observer")),
    );
    eprintln!("no cmd_vel grant: cmd_vel writer {w:?}, leg_force samples {got} (it may read)");
    assert!(
        w.is_err(),
        "RustDDS should refuse the observer a cmd_vel writer"
    );
    // The same observer with a governance of its own that turns write access control off for
    // rt/cmd_vel (validly signed by the permissions CA): its RustDDS then creates the writer,
    // and only the node's check of the remote permissions stands between it and the gait.
    let lax = lax_observer(&ks, &dir.join("lax_observer"));
    let (w, got) = rogue("quartic_gait_observer", Some(&lax));
    eprintln!(
        "no cmd_vel grant, own write check off: cmd_vel writer {w:?}, leg_force samples {got}"
    );
    let (w, got) = rogue("unsecured_peer", None);
    eprintln!("unsecured: cmd_vel writer {w:?}, leg_force samples {got}");
    assert_eq!(got, 0, "an unsecured peer got leg_force");
    // The commanded speed is still the authorized one, in fresh samples.
    let _ = drain(&gs);
    let mut fresh = 0;
    let ok = wait_for(Duration::from_secs(30), || {
        let (s, n) = drain(&gs);
        fresh += n;
        if s.is_some() {
            state = s;
        }
        fresh >= 100
    });
    assert!(ok, "the authorized peer lost gait_state");
    let after = state.clone().unwrap();
    assert_eq!(
        after.commanded_speed, AUTHORIZED_SPEED,
        "an unauthorized cmd_vel changed the gait"
    );
    drop((lf, gs, vel, cmd));
    let s = stop_node(&mut run, &log);
    stop_capture(cap);
    eprintln!("secure run summary: {s}");
    assert_eq!(s["contiguous"], serde_json::Value::Bool(true), "{s}");
    let secure_bytes = std::fs::read(&pcap_secure).unwrap();
    eprintln!("secure capture: {} bytes", secure_bytes.len());
    assert!(secure_bytes.len() > 100_000, "the capture saw the traffic");
    assert!(
        !contains(&secure_bytes, &marker),
        "plaintext gait_state in the secure run's packets"
    );
    let text = read(&log);
    for l in text.lines().filter(|l| l.starts_with("[WARN]")) {
        eprintln!("secure run, node: {l}");
    }
    assert_eq!(text.matches("security:").count(), 1, "{text}");

    // Unsecured run (no ROS_SECURITY_ENABLE): unchanged behaviour, plaintext on the wire.
    let pcap_plain = dir.join("plain.pcap");
    let cap = capture(&pcap_plain, &dir.join("tcpdump_plain.log"));
    let log = start_node(&mut run, "plain", &[]);
    let mut p = Peer::new(DOMAIN, "unsecured_peer", None).unwrap();
    let lf = p
        .sub(&topics::LEG_FORCE, "geometry_msgs", "WrenchStamped")
        .unwrap();
    let gs = p
        .sub(&topics::GAIT_STATE, "quartic_gait", "GaitState")
        .unwrap();
    let mut n = 0;
    assert!(
        wait_for(Duration::from_secs(90), || {
            n += drain::<GaitState>(&gs).1;
            n >= 100
        }),
        "unsecured: no gait_state"
    );
    // A reliable reader of leg_force that leaves without being read to the end, as the observer
    // does in the secure run: do the node's publish errors (counted, not asserted) follow it?
    {
        let mut q = Peer::new(DOMAIN, "leaving_peer", None).unwrap();
        let l = q
            .sub(&topics::LEG_FORCE, "geometry_msgs", "WrenchStamped")
            .unwrap();
        let mut got = 0;
        wait_for(Duration::from_secs(5), || {
            got += drain::<WrenchStamped>(&l).1;
            false
        });
        eprintln!("leaving peer read {got} leg_force samples, then left");
    }
    // 10 s more of the node publishing to the remaining reader, for its publish-error count.
    wait_for(Duration::from_secs(10), || {
        drain::<WrenchStamped>(&lf);
        drain::<GaitState>(&gs);
        false
    });
    drop((lf, gs, p));
    let s = stop_node(&mut run, &log);
    eprintln!("unsecured run summary: {s}");
    for l in read(&log).lines().filter(|l| l.starts_with("[WARN]")) {
        eprintln!("unsecured run, node: {l}");
    }
    stop_capture(cap);
    let text = read(&log);
    assert!(
        !text.contains("security"),
        "no security line without ROS_SECURITY_ENABLE: {text}"
    );
    assert_eq!(s["contiguous"], serde_json::Value::Bool(true), "{s}");
    let plain = std::fs::read(&pcap_plain).unwrap();
    assert!(
        contains(&plain, &marker),
        "the unsecured run's gait_state should be plaintext"
    );
    eprintln!("unsecured capture: {} bytes, marker present", plain.len());

    // Permissive (strategy unset) with an enclave that does not exist: unsecured, one warning.
    let log = start_node(
        &mut run,
        "permissive",
        &[
            ("ROS_SECURITY_ENABLE", "true"),
            ("ROS_SECURITY_KEYSTORE", &ks_s),
            ("ROS_SECURITY_ENCLAVE_OVERRIDE", "/nobody"),
        ],
    );
    let mut p = Peer::new(DOMAIN, "unsecured_peer", None).unwrap();
    let gs = p
        .sub(&topics::GAIT_STATE, "quartic_gait", "GaitState")
        .unwrap();
    let mut n = 0;
    assert!(
        wait_for(Duration::from_secs(90), || {
            n += drain(&gs).1;
            n >= 10
        }),
        "permissive: no gait_state: {}",
        read(&log)
    );
    drop((gs, p));
    let _ = stop_node(&mut run, &log);
    let text = read(&log);
    assert_eq!(
        text.matches("running UNSECURED").count(),
        1,
        "one warning: {text}"
    );
    assert!(
        text.contains("enclaves/nobody: enclave directory missing"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(dir);
}
