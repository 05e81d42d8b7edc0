//! An offline run of the node's loop recorded as a bag: the same [`RtCore`] ticks at
//! t_k = k / rate_hz from the limit-cycle apex, the same conversions ([`crate::ros::convert`]),
//! the same topics, types and QoS as the node (README "Topics and QoS"), stamped with
//! simulated time (t = 0 is 0 ns) and with `/clock` at every tick.

use std::path::{Path, PathBuf};

use super::{BagError, BagOptions, BagWriter, Durability, Qos, Reliability, Topic};
use crate::model::running::RunningParams;
use crate::ros::convert::{self, LoopDiagnostics};
use crate::ros::msg::builtin_interfaces::Time;
use crate::ros::msg::diagnostic_msgs::DiagnosticArray;
use crate::ros::msg::geometry_msgs::WrenchStamped;
use crate::ros::msg::nav_msgs::Odometry;
use crate::ros::msg::quartic_gait::{GaitEvent, GaitState};
use crate::ros::msg::rosgraph_msgs::Clock;
use crate::ros::msg::std_msgs::Header;
use crate::ros::msg::tf2_msgs::TFMessage;
use crate::rt::{Capacities, ResetPoint, RtStats, rt_pair};
use crate::sim::EventKind;

/// What to record.
#[derive(Clone, Debug)]
pub struct GaitBagSpec {
    /// Model parameters (the run starts at the apex of their limit cycle).
    pub params: RunningParams,
    /// Strides (apex events) to record; the bag ends with the tick holding the last apex.
    pub strides: usize,
    /// Tick rate [Hz] (the node's `rate_hz`).
    pub rate_hz: f64,
    /// `header.frame_id` of every stamped message (the node's `world_frame`).
    pub world_frame: String,
    /// Also record `/tf` (the node's `publish_tf`).
    pub publish_tf: bool,
    /// `hardware_id` of `/diagnostics` (the node's fully qualified name).
    pub hardware_id: String,
}

impl GaitBagSpec {
    /// The node's defaults: 1 kHz, frame `odom`, no `/tf`, node `/quartic_gait_node`.
    pub fn new(params: RunningParams, strides: usize) -> Self {
        Self {
            params,
            strides,
            rate_hz: 1000.0,
            world_frame: "odom".into(),
            publish_tf: false,
            hardware_id: format!("/{}", crate::config::NODE_NAME),
        }
    }
}

/// What was recorded.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct GaitBagSummary {
    /// The bag directory.
    pub path: PathBuf,
    /// Ticks recorded.
    pub ticks: u64,
    /// Messages per topic, in the order the topics were added.
    pub counts: Vec<(String, u64)>,
}

/// Why a recording failed.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The bag could not be written.
    #[error(transparent)]
    Bag(#[from] BagError),
    /// The limit cycle or the simulation failed.
    #[error("{0}")]
    Sim(String),
}

/// Stamp of loop time `t`: round(t·1e9) ns, as the node's `StampOrigin` with origin 0.
fn stamp(t: f64) -> Result<(Time, u64), RecordError> {
    let ns = (t * 1e9).round();
    if !(ns.is_finite() && (0.0..9.0e18).contains(&ns)) {
        return Err(RecordError::Sim(format!("time {t} s has no stamp")));
    }
    let ns = ns as i64;
    let time = Time::from_nanos(ns).map_err(|e| RecordError::Sim(e.to_string()))?;
    Ok((time, ns as u64))
}

struct Topics {
    clock: Topic,
    tf: Option<Topic>,
    leg_force: Topic,
    com_odom: Topic,
    gait_state: Topic,
    gait_events: Topic,
    diagnostics: Topic,
}

/// Records `spec` into the new bag directory `dir`.
pub fn record(
    spec: &GaitBagSpec,
    dir: &Path,
    options: BagOptions,
) -> Result<GaitBagSummary, RecordError> {
    if spec.strides == 0 {
        return Err(RecordError::Sim("--strides must be at least 1".into()));
    }
    let start =
        ResetPoint::limit_cycle(spec.params).map_err(|e| RecordError::Sim(e.to_string()))?;
    let (mut core, mut io) = rt_pair(start, start.speed, spec.rate_hz, Capacities::default())
        .map_err(|e| RecordError::Sim(e.to_string()))?;
    let mut bag = BagWriter::create(dir, options)?;
    let stream = Qos::reliable(10);
    let topics = Topics {
        clock: bag.add_topic::<Clock>(
            "/clock",
            Qos {
                depth: 1,
                reliability: Reliability::BestEffort,
                ..Qos::reliable(1)
            },
        )?,
        tf: if spec.publish_tf {
            Some(bag.add_topic::<TFMessage>("/tf", Qos::reliable(100))?)
        } else {
            None
        },
        leg_force: bag.add_topic::<WrenchStamped>("/leg_force", stream)?,
        com_odom: bag.add_topic::<Odometry>("/com_odom", stream)?,
        gait_state: bag.add_topic::<GaitState>("/gait_state", stream)?,
        gait_events: bag.add_topic::<GaitEvent>(
            "/gait_events",
            Qos {
                durability: Durability::TransientLocal,
                ..Qos::reliable(1000)
            },
        )?,
        diagnostics: bag.add_topic::<DiagnosticArray>("/diagnostics", Qos::reliable(10))?,
    };
    let frame = spec.world_frame.as_str();
    let mut apexes = 0usize;
    let mut k: u64 = 0;
    let mut next_diag = 1.0;
    let mut window_ticks = 0u64;
    let mut window_start = 0.0;
    while apexes < spec.strides {
        core.run_due(core.deadline_ns(k));
        k += 1;
        if RtStats::get(&io.stats.faults) > 0 {
            return Err(RecordError::Sim(format!(
                "the model failed at tick {} (t = {:.6} s): it fell or lost contact; check the parameters with `quartic_gait limit-cycle`",
                k - 1,
                core.tick_time(k - 1)
            )));
        }
        while let Ok(e) = io.events.pop() {
            let (time, ns) = stamp(e.event.t)?;
            if let Some(m) = convert::event_message(&e, time, frame) {
                bag.write(topics.gait_events, ns, &m)?;
            }
            if e.event.kind == EventKind::Apex {
                apexes += 1;
            }
        }
        while let Ok(r) = io.samples.pop() {
            let t = r.sample.t;
            let (time, ns) = stamp(t)?;
            bag.write(topics.clock, ns, &Clock { clock: time })?;
            let Some((wrench, odom, state)) = convert::tick_messages(&r, time, frame) else {
                return Err(RecordError::Sim(format!(
                    "a non-finite state at t = {t} s: the model diverged"
                )));
            };
            if let Some(tf) = topics.tf {
                let header = Header {
                    stamp: time,
                    frame_id: frame.to_string(),
                };
                bag.write(tf, ns, &convert::tf_message(&r, &header))?;
            }
            bag.write(topics.leg_force, ns, &wrench)?;
            bag.write(topics.com_odom, ns, &odom)?;
            bag.write(topics.gait_state, ns, &state)?;
            if t > window_start {
                window_ticks += 1;
            }
            if t >= next_diag {
                let elapsed = t - window_start;
                let d = LoopDiagnostics {
                    rate_hz_target: spec.rate_hz,
                    rate_hz_achieved: if elapsed > 0.0 {
                        window_ticks as f64 / elapsed
                    } else {
                        0.0
                    },
                    commanded_speed: r.commanded_speed,
                    actual_speed: convert::finite_or_zero(r.sample.last_apex_speed),
                    ..LoopDiagnostics::default()
                };
                let msg = convert::diagnostics_message(time, &spec.hardware_id, &d);
                bag.write(topics.diagnostics, ns, &msg)?;
                window_ticks = 0;
                window_start = t;
                next_diag += 1.0;
            }
        }
    }
    let mut counts = vec![("/clock".to_owned(), bag.count(topics.clock))];
    if let Some(tf) = topics.tf {
        counts.push(("/tf".into(), bag.count(tf)));
    }
    for (name, t) in [
        ("/leg_force", topics.leg_force),
        ("/com_odom", topics.com_odom),
        ("/gait_state", topics.gait_state),
        ("/gait_events", topics.gait_events),
        ("/diagnostics", topics.diagnostics),
    ] {
        counts.push((name.to_owned(), bag.count(t)));
    }
    let path = bag.finish()?;
    Ok(GaitBagSummary {
        path,
        ticks: k,
        counts,
    })
}
