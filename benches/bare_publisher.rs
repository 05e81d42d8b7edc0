//! Bare ros2-client publisher: the node's DDS stack without its model or loop thread, so the
//! benchmark can state the node's CPU as a ratio to what ros2-client costs by itself.
//!
//! It creates what the node creates on DDS (a node with rosout and parameter services, the
//! same six publishers and four subscriptions, from the same topic table and QoS), and then
//! publishes, on absolute 1 ms deadlines from the main thread, what the node publishes at
//! 1 kHz idle: `leg_force`, `com_odom`, `gait_state` every tick (`/tf` is off by default, as
//! on the node), `gait_events` at each event, `/diagnostics` once a second. The messages are
//! the crate's own types, converted by the node's own functions from one second of the
//! default gait computed once at start-up and replayed, so the bytes on the wire are the
//! node's, byte for byte in size.
//!
//!   bare_publisher SECONDS     (prints one JSON line at the end; SIGINT/SIGTERM end it early)
//!
//! Environment: ROS_DOMAIN_ID, ROS_LOCALHOST_ONLY (as the node).

use std::net::Ipv4Addr;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use ros2_client::dds::rustdds::DomainParticipantBuilder;
use ros2_client::{Context, MessageTypeName, Name, NodeName, NodeOptions, Publisher};

use quartic_gait::model::running::RunningParams;
use quartic_gait::node::{DdsEnv, qos};
use quartic_gait::ros::RosMessage;
use quartic_gait::ros::msg::builtin_interfaces::Time;
use quartic_gait::rt::{Capacities, EventRecord, ResetPoint, TickRecord, rt_pair};
use quartic_gait::telemetry::convert::{event_message, tick_messages};
use quartic_gait::telemetry::diagnostics::{LoopDiagnostics, diagnostics_message};
use quartic_gait::telemetry::topics::{self, TopicSpec};

type BoxError = Box<dyn std::error::Error>;

const RATE_HZ: u64 = 1000;
const PERIOD_NS: i64 = 1_000_000_000 / RATE_HZ as i64;

fn topic<M: RosMessage>(
    node: &mut ros2_client::Node,
    spec: &TopicSpec<M>,
) -> Result<ros2_client::dds::rustdds::Topic, BoxError> {
    // The node's namespace is "/" by default: its relative names resolve to "/name".
    let name = Name::parse(&spec.root_name()).map_err(|e| format!("{}: {e:?}", spec.name))?;
    node.create_topic(
        &name,
        MessageTypeName::new(M::PACKAGE, M::NAME),
        &qos::profile(spec.qos),
    )
    .map_err(|e| format!("{}: {e:?}", spec.name).into())
}

fn publisher<M: RosMessage + ros2_client::Message>(
    node: &mut ros2_client::Node,
    spec: &TopicSpec<M>,
) -> Result<Publisher<M>, BoxError> {
    let t = topic(node, spec)?;
    node.create_publisher::<M>(&t, Some(qos::profile(spec.qos)))
        .map_err(|e| format!("{}: {e:?}", spec.name).into())
}

fn subscription<M: RosMessage + ros2_client::Message + 'static>(
    node: &mut ros2_client::Node,
    spec: &TopicSpec<M>,
) -> Result<ros2_client::Subscription<M>, BoxError> {
    let t = topic(node, spec)?;
    node.create_subscription::<M>(&t, Some(qos::profile(spec.qos)))
        .map_err(|e| format!("{}: {e:?}", spec.name).into())
}

/// The replayed second: its ticks, and its events with the tick each is published at.
type Replay = (Vec<TickRecord>, Vec<(usize, EventRecord)>);

/// One second of the default gait at 1 kHz, and each event with the tick it is published at
/// (the node publishes an event in the same drain as the tick after it).
fn one_second() -> Result<Replay, BoxError> {
    let start = ResetPoint::limit_cycle(RunningParams::marathon())?;
    let (mut core, mut io) = rt_pair(start, start.speed, RATE_HZ as f64, Capacities::default())?;
    for k in 0..RATE_HZ {
        core.run_due(core.deadline_ns(k));
    }
    let mut ticks = Vec::new();
    while let Ok(r) = io.samples.pop() {
        ticks.push(r);
    }
    let mut events = Vec::new();
    while let Ok(e) = io.events.pop() {
        let k = ((e.event.t * RATE_HZ as f64).ceil() as usize).min(ticks.len() - 1);
        events.push((k, e));
    }
    Ok((ticks, events))
}

fn monotonic_ns() -> i64 {
    let ts = rustix::time::clock_gettime(rustix::time::ClockId::Monotonic);
    ts.tv_sec * 1_000_000_000 + ts.tv_nsec
}

fn main() -> Result<(), BoxError> {
    let seconds: f64 = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(30.0);
    let stop = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(sig, stop.clone())?;
    }
    let (ticks, events) = one_second()?;

    let env = DdsEnv::from_env().map_err(|e| e.to_string())?;
    let mut dpb = DomainParticipantBuilder::new(env.domain_id);
    if env.localhost_only {
        dpb = dpb.with_only_networks([Ipv4Addr::LOCALHOST]);
    }
    let ctx = Context::from_domain_participant(dpb.build()?)?;
    // As the node: rosout and the parameter services (they are part of its DDS stack's cost).
    let options = NodeOptions::new()
        .enable_rosout(true)
        .start_parameter_services(true);
    let mut node = ctx.new_node(NodeName::new("/", "qg_bare_publisher")?, options)?;
    let leg_force = publisher(&mut node, &topics::LEG_FORCE)?;
    let com_odom = publisher(&mut node, &topics::COM_ODOM)?;
    let gait_state = publisher(&mut node, &topics::GAIT_STATE)?;
    let gait_events = publisher(&mut node, &topics::GAIT_EVENTS)?;
    let diagnostics = publisher(&mut node, &topics::DIAGNOSTICS)?;
    // Created as the node creates it, unused as on the node with publish_tf false.
    let _tf = publisher(&mut node, &topics::TF)?;
    // The node's readers, idle here as at an idle node; kept alive to the end.
    let _subs = (
        subscription(&mut node, &topics::CMD_VEL)?,
        subscription(&mut node, &topics::CMD_AMPLITUDE)?,
        subscription(&mut node, &topics::CLOCK)?,
        subscription(&mut node, &topics::MEASURED_ODOM)?,
    );
    let spinner = node.spinner()?;
    let spin_task = smol::spawn(spinner.spin());

    let wall0 = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)?
        .as_nanos() as i64;
    let mono0 = monotonic_ns();
    let n = (seconds * RATE_HZ as f64) as u64;
    let diag = LoopDiagnostics {
        rate_hz_target: RATE_HZ as f64,
        rate_hz_achieved: RATE_HZ as f64,
        ..LoopDiagnostics::default()
    };
    let (mut published, mut errors) = (0u64, 0u64);
    let mut count = |ok: bool| {
        if ok {
            published += 1;
        } else {
            errors += 1;
        }
    };
    let mut k = 0u64;
    while k < n && !stop.load(Ordering::Relaxed) {
        let deadline = mono0 + k as i64 * PERIOD_NS;
        let ts = rustix::time::Timespec {
            tv_sec: deadline.div_euclid(1_000_000_000),
            tv_nsec: deadline.rem_euclid(1_000_000_000),
        };
        let _ = rustix::thread::clock_nanosleep_absolute(rustix::time::ClockId::Monotonic, &ts);
        let i = (k % RATE_HZ) as usize;
        let stamp = Time::from_nanos(wall0 + k as i64 * PERIOD_NS)?;
        for (_, e) in events.iter().filter(|(j, _)| *j == i) {
            if let Some(m) = event_message(e, stamp, "odom") {
                count(gait_events.publish(m).is_ok());
            }
        }
        if let Some((f, o, g)) = tick_messages(&ticks[i], stamp, "odom") {
            count(leg_force.publish(f).is_ok());
            count(com_odom.publish(o).is_ok());
            count(gait_state.publish(g).is_ok());
        }
        if i == 0 {
            let m = diagnostics_message(stamp, "/qg_bare_publisher", &diag);
            count(diagnostics.publish(m).is_ok());
        }
        k += 1;
    }
    node.stop_spinner();
    drop(spin_task);
    println!(
        "{{\"ticks\": {k}, \"published\": {published}, \"publish_errors\": {errors}, \"elapsed_s\": {:.3}}}",
        (monotonic_ns() - mono0) as f64 / 1e9
    );
    Ok(())
}
