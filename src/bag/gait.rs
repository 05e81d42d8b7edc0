//! An offline run of the node's loop recorded as a bag: the same loop ([`crate::rt::RtCore`])
//! ticks at t_k = k / rate_hz from the limit-cycle apex, and the same telemetry path
//! ([`crate::telemetry::Drain`]) writes the node's topics with their types and QoS
//! ([`crate::telemetry::topics`]) into MCAP channels instead of DDS publishers, stamped with
//! simulated time (t = 0 is 0 ns), with `/clock` at every tick.

use std::path::{Path, PathBuf};

use std::sync::Arc;

use super::{BagError, BagOptions, BagWriter, Topic};
use crate::model::running::RunningParams;
use crate::ros::RosMessage;
use crate::ros::msg::diagnostic_msgs::DiagnosticArray;
use crate::ros::msg::quartic_gait::GaitEvent;
use crate::ros::msg::rosgraph_msgs::Clock;
use crate::rt::{Capacities, EventRecord, ResetPoint, RtStats, rt_pair};
use crate::sim::EventKind;
use crate::telemetry::sink::Withheld;
use crate::telemetry::topics::{self, TopicSpec};
use crate::telemetry::{
    Drain, DrainSettings, IoCounters, Stamp, TelemetrySink, TickMessages, Timebase,
};

/// What to record.
#[derive(Clone, Debug)]
pub struct GaitBagSpec {
    /// Model parameters (the run starts at the apex of their limit cycle).
    pub params: RunningParams,
    /// Strides (apex events) to record; the bag ends with the tick holding the last apex.
    pub strides: usize,
    /// Tick rate (Hz; the node's `rate_hz`).
    pub rate_hz: f64,
    /// `header.frame_id` of every stamped message (the node's `world_frame`).
    pub world_frame: String,
    /// Also record `/tf` (the node's `publish_tf`).
    pub publish_tf: bool,
    /// `hardware_id` of `/diagnostics` (the node's fully qualified name).
    pub hardware_id: String,
}

impl GaitBagSpec {
    /// The node's defaults: 1 kHz, frame `odom`, no `/tf`, the node's default name.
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

/// The bag's channels, one per topic of the node (and `/clock`), as the sink of the drain.
struct BagSink {
    bag: BagWriter,
    clock: Topic,
    tf: Option<Topic>,
    leg_force: Topic,
    com_odom: Topic,
    gait_state: Topic,
    gait_events: Topic,
    diagnostics: Topic,
    apexes: usize,
}

fn add<M: RosMessage>(bag: &mut BagWriter, spec: &TopicSpec<M>) -> Result<Topic, BagError> {
    bag.add_topic::<M>(&spec.root_name(), spec.qos)
}

/// Log time of a stamp (offline stamps start at 0).
fn log_time(stamp: Stamp) -> Result<u64, RecordError> {
    u64::try_from(stamp.ns)
        .map_err(|_| RecordError::Sim(format!("stamp {} ns is before the bag's start", stamp.ns)))
}

impl BagSink {
    fn create(mut bag: BagWriter, publish_tf: bool) -> Result<Self, BagError> {
        Ok(Self {
            clock: add(&mut bag, &topics::CLOCK)?,
            tf: if publish_tf {
                Some(add(&mut bag, &topics::TF)?)
            } else {
                None
            },
            leg_force: add(&mut bag, &topics::LEG_FORCE)?,
            com_odom: add(&mut bag, &topics::COM_ODOM)?,
            gait_state: add(&mut bag, &topics::GAIT_STATE)?,
            gait_events: add(&mut bag, &topics::GAIT_EVENTS)?,
            diagnostics: add(&mut bag, &topics::DIAGNOSTICS)?,
            bag,
            apexes: 0,
        })
    }

    fn counts(&self) -> Vec<(String, u64)> {
        let mut topics = vec![(topics::CLOCK.root_name(), self.clock)];
        if let Some(tf) = self.tf {
            topics.push((topics::TF.root_name(), tf));
        }
        topics.extend([
            (topics::LEG_FORCE.root_name(), self.leg_force),
            (topics::COM_ODOM.root_name(), self.com_odom),
            (topics::GAIT_STATE.root_name(), self.gait_state),
            (topics::GAIT_EVENTS.root_name(), self.gait_events),
            (topics::DIAGNOSTICS.root_name(), self.diagnostics),
        ]);
        topics
            .into_iter()
            .map(|(name, t)| (name, self.bag.count(t)))
            .collect()
    }
}

impl TelemetrySink for BagSink {
    type Error = RecordError;

    fn tick(&mut self, m: TickMessages) -> Result<(), RecordError> {
        let ns = log_time(m.stamp)?;
        self.bag.write(
            self.clock,
            ns,
            &Clock {
                clock: m.stamp.time,
            },
        )?;
        if let (Some(topic), Some(tf)) = (self.tf, &m.tf) {
            self.bag.write(topic, ns, tf)?;
        }
        self.bag.write(self.leg_force, ns, &m.leg_force)?;
        self.bag.write(self.com_odom, ns, &m.com_odom)?;
        self.bag.write(self.gait_state, ns, &m.gait_state)?;
        Ok(())
    }

    fn event(
        &mut self,
        record: &EventRecord,
        message: Option<(Stamp, GaitEvent)>,
    ) -> Result<(), RecordError> {
        if let Some((stamp, m)) = message {
            self.bag.write(self.gait_events, log_time(stamp)?, &m)?;
        }
        if record.event.kind == EventKind::Apex && record.resync.is_none() {
            self.apexes += 1;
        }
        Ok(())
    }

    fn diagnostics(&mut self, stamp: Stamp, m: DiagnosticArray) -> Result<(), RecordError> {
        self.bag.write(self.diagnostics, log_time(stamp)?, &m)?;
        Ok(())
    }

    fn withheld(&mut self, t: f64, why: Withheld) -> Result<(), RecordError> {
        Err(RecordError::Sim(match why {
            Withheld::NoStamp => format!("time {t} s has no stamp"),
            Withheld::NonFinite => format!("a non-finite state at t = {t} s: the model diverged"),
        }))
    }
}

/// Records `spec` into the new bag directory `dir`.
pub fn record(
    spec: &GaitBagSpec,
    dir: &Path,
    options: BagOptions,
) -> Result<GaitBagSummary, RecordError> {
    if spec.strides == 0 {
        return Err(RecordError::Sim("`strides` must be at least 1".into()));
    }
    let start =
        ResetPoint::limit_cycle(spec.params).map_err(|e| RecordError::Sim(e.to_string()))?;
    let (mut core, io) = rt_pair(start, start.speed, spec.rate_hz, Capacities::default())
        .map_err(|e| RecordError::Sim(e.to_string()))?;
    let mut sink = BagSink::create(BagWriter::create(dir, options)?, spec.publish_tf)?;
    let stats = io.stats.clone();
    let mut drain = Drain::new(
        io.samples,
        io.events,
        io.stats,
        Arc::new(IoCounters::default()),
        Timebase::Offline,
        spec.rate_hz,
        spec.hardware_id.clone(),
    );
    let settings = DrainSettings {
        frame: spec.world_frame.clone(),
        publish_tf: spec.publish_tf,
        regulating: false,
        feedback: None,
    };
    let mut k: u64 = 0;
    while sink.apexes < spec.strides {
        core.run_due(core.deadline_ns(k));
        k += 1;
        if RtStats::get(&stats.faults) > 0 {
            return Err(RecordError::Sim(format!(
                "the model failed at tick {} (t = {:.6} s): it fell or lost contact; check the parameters with `quartic_gait limit-cycle`",
                k - 1,
                core.tick_time(k - 1)
            )));
        }
        drain.drain(&mut sink, &settings)?;
    }
    let counts = sink.counts();
    let path = sink.bag.finish()?;
    Ok(GaitBagSummary {
        path,
        ticks: k,
        counts,
    })
}
