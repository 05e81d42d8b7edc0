//! Helpers of the SROS2 tests (`tests/node_secure*.rs`): scratch directories, keystores made by
//! the `quartic_gait security` subcommands, running the node with `ROS_SECURITY_*`, bounded
//! waits, RustDDS peers. Included with `#[path]` by those tests and by `benches/secure_cost.rs`
//! (not from `common/mod.rs`: it needs the `security` feature and `CARGO_BIN_EXE_*`).
#![allow(dead_code)]

use std::fs;
use std::net::Ipv4Addr;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use quartic_gait::node::qos;
use quartic_gait::telemetry::topics;
use ros2_client::dds::rustdds::{DomainParticipantBuilder, DomainParticipantSecurityConfigFiles};
use ros2_client::{Context, MessageTypeName, Name, NodeName, NodeOptions, Publisher, Subscription};

fn manifest_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh scratch directory under the system temp dir (removed first if it exists).
pub fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("qg_sec_{}_{tag}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `quartic_gait security ARGS` and asserts success.
#[track_caller]
pub fn security_cli(args: &[&str], domain: u16) {
    let out = Command::new(env!("CARGO_BIN_EXE_quartic_gait"))
        .arg("security")
        .args(args)
        .env("ROS_DOMAIN_ID", domain.to_string())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "security {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The repository's policy, `params/quartic_gait_policy.xml`.
pub fn policy() -> PathBuf {
    manifest_dir().join("params/quartic_gait_policy.xml")
}

/// A keystore at `dir` for `domain` with the given enclaves: permissions from the shipped
/// policy for the enclaves it names, SROS2's default (allow all) for the others.
pub fn keystore(dir: &Path, domain: u16, enclaves: &[&str]) {
    let d = dir.to_str().unwrap();
    security_cli(&["create-keystore", d], domain);
    let p = policy();
    let named = quartic_gait::security::policy::enclaves(&fs::read_to_string(&p).unwrap()).unwrap();
    for e in enclaves {
        security_cli(&["create-enclave", d, e], domain);
        if named.iter().any(|n| n == e) {
            security_cli(&["create-permission", d, e, p.to_str().unwrap()], domain);
        }
    }
}

/// The node's command: `ROS_LOCALHOST_ONLY=1`, the domain, stderr to `log`, no security
/// variables (callers add them).
pub fn node_command(domain: u16, args: &[&str], log: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_quartic_gait_node"));
    c.args(args)
        .env("ROS_DOMAIN_ID", domain.to_string())
        .env("ROS_LOCALHOST_ONLY", "1")
        .env_remove("ROS_SECURITY_ENABLE")
        .env_remove("ROS_SECURITY_STRATEGY")
        .env_remove("ROS_SECURITY_KEYSTORE")
        .env_remove("ROS_SECURITY_ENCLAVE_OVERRIDE")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(fs::File::create(log).unwrap());
    c
}

/// Waits at most `limit` for `child` to exit; kills it and returns `None` if it does not.
pub fn wait_exit(child: &mut Child, limit: Duration) -> Option<i32> {
    let end = Instant::now() + limit;
    while Instant::now() < end {
        if let Ok(Some(s)) = child.try_wait() {
            return Some(s.code().unwrap_or(-1));
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let _ = child.kill();
    let _ = child.wait();
    None
}

/// Polls `f` every 50 ms for at most `limit`; whether it became true.
pub fn wait_for(limit: Duration, mut f: impl FnMut() -> bool) -> bool {
    let end = Instant::now() + limit;
    while Instant::now() < end {
        if f() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    f()
}

/// SIGINT to `child` (the node's clean stop), then a bounded wait; its exit code.
pub fn interrupt(child: &mut Child) -> Option<i32> {
    let _ = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    wait_exit(child, Duration::from_secs(30))
}

/// Runs the calling test binary's ignored test `inner` inside a private network namespace
/// (`tests/netns_run.sh`), bounded to 15 minutes; asserts that it passed.
#[track_caller]
pub fn run_in_namespace(inner: &str) {
    let status = Command::new("timeout")
        .args(["-k", "10", "900"])
        .arg(manifest_dir().join("tests/netns_run.sh"))
        .arg(std::env::current_exe().unwrap())
        .args([
            inner,
            "--exact",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .status()
        .expect("run tests/netns_run.sh");
    assert!(status.success(), "{inner} failed: {status}");
}

/// The text of a log file (empty if unreadable).
pub fn read(log: &Path) -> String {
    fs::read_to_string(log).unwrap_or_default()
}

/// A RustDDS participant on loopback on `domain`, secured by `enclave` if given, with one ROS
/// node.
pub struct Peer {
    node: ros2_client::Node,
    _ctx: Context,
}

impl Peer {
    pub fn new(domain: u16, name: &str, enclave: Option<&Path>) -> Result<Self, String> {
        let mut b = DomainParticipantBuilder::new(domain).with_only_networks([Ipv4Addr::LOCALHOST]);
        if let Some(dir) = enclave {
            b = b.builtin_security(
                DomainParticipantSecurityConfigFiles::with_ros_default_names(dir, String::new()),
            );
        }
        let dp = b.build().map_err(|e| format!("participant: {e:?}"))?;
        let ctx = Context::from_domain_participant(dp).map_err(|e| format!("context: {e:?}"))?;
        let node = ctx
            .new_node(
                NodeName::new("/", name).unwrap(),
                NodeOptions::new().enable_rosout(false),
            )
            .map_err(|e| format!("node: {e:?}"))?;
        Ok(Self { node, _ctx: ctx })
    }

    pub fn topic<M>(
        &self,
        spec: &topics::TopicSpec<M>,
        pkg: &str,
        ty: &str,
    ) -> Result<ros2_client::dds::rustdds::Topic, String> {
        self.node
            .create_topic(
                &Name::new("/", spec.name).unwrap(),
                MessageTypeName::new(pkg, ty),
                &qos::profile(spec.qos),
            )
            .map_err(|e| format!("topic {}: {e:?}", spec.name))
    }

    pub fn sub<M: ros2_client::Message + 'static>(
        &mut self,
        spec: &topics::TopicSpec<M>,
        pkg: &str,
        ty: &str,
    ) -> Result<Subscription<M>, String> {
        let t = self.topic(spec, pkg, ty)?;
        self.node
            .create_subscription(&t, Some(qos::profile(spec.qos)))
            .map_err(|e| format!("reader {}: {e:?}", spec.name))
    }

    pub fn publisher<M: ros2_client::Message>(
        &mut self,
        spec: &topics::TopicSpec<M>,
        pkg: &str,
        ty: &str,
    ) -> Result<Publisher<M>, String> {
        let t = self.topic(spec, pkg, ty)?;
        self.node
            .create_publisher(&t, Some(qos::profile(spec.qos)))
            .map_err(|e| format!("writer {}: {e:?}", spec.name))
    }
}

/// Takes everything waiting; the last sample, if any, and how many.
pub fn drain<M: 'static + serde::de::DeserializeOwned>(s: &Subscription<M>) -> (Option<M>, usize) {
    let (mut last, mut n) = (None, 0);
    while let Ok(Some((m, _))) = s.take() {
        last = Some(m);
        n += 1;
    }
    (last, n)
}

/// CPU seconds (user + system) of process `pid` so far, from `/proc/<pid>/stat`.
pub fn cpu_seconds(pid: u32) -> f64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
    let after = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<f64> = after
        .split_whitespace()
        .map(|x| x.parse().unwrap_or(0.0))
        .collect();
    // utime and stime, in clock ticks of 1/100 s (USER_HZ on Linux).
    (f.get(11).copied().unwrap_or(0.0) + f.get(12).copied().unwrap_or(0.0)) / 100.0
}
