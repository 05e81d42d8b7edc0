//! The node's DDS side of the telemetry path: publishers and subscriptions created from the
//! topic table ([`crate::telemetry::topics`]), the [`DdsSink`] that publishes what the drain
//! hands it, and the publishing thread (`qg-pub`) that runs the drain. All DDS writes happen on
//! that thread, none on the loop's.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use ros2_client::ros2::LogLevel;
use ros2_client::{MessageTypeName, Name, Publisher, Subscription};

use super::control::Control;
use super::log::Logger;
use super::startup::Startup;
use super::{NodeError, dds_error, lock, qos};
use crate::ros::RosMessage;
use crate::ros::msg::diagnostic_msgs::DiagnosticArray;
use crate::ros::msg::geometry_msgs::WrenchStamped;
use crate::ros::msg::nav_msgs::Odometry;
use crate::ros::msg::quartic_gait::{GaitEvent, GaitState};
use crate::ros::msg::tf2_msgs::TFMessage;
use crate::rt::EventRecord;
use crate::rt::shared::SharedLoop;
use crate::rt::wake::WakeWaiter;
use crate::telemetry::sink::Withheld;
use crate::telemetry::topics::{self, TopicSpec};
use crate::telemetry::{
    Drain, DrainSettings, IoCounters, Stamp, Summary, TelemetrySink, TickMessages,
};

/// Resolves a topic name against the namespace (`leg_force` → `/ns/leg_force`).
fn resolve(namespace: &str, name: &str) -> String {
    if name.starts_with('/') {
        name.to_string()
    } else {
        format!("{}/{}", namespace.trim_end_matches('/'), name)
    }
}

/// Creates topics of the table on one node, with the namespace and remaps of the command line.
pub(crate) struct TopicFactory<'a> {
    pub node: &'a mut ros2_client::Node,
    pub startup: &'a Startup,
}

impl TopicFactory<'_> {
    fn topic<M: RosMessage>(
        &mut self,
        spec: &TopicSpec<M>,
    ) -> Result<ros2_client::dds::rustdds::Topic, NodeError> {
        let full = self
            .startup
            .remap(&resolve(&self.startup.namespace, spec.name));
        let name = Name::parse(&full)
            .map_err(|e| NodeError::Config(format!("topic name {full:?}: {e:?}")))?;
        self.node
            .create_topic(
                &name,
                MessageTypeName::new(M::PACKAGE, M::NAME),
                &qos::profile(spec.qos),
            )
            .map_err(dds_error(spec.name))
    }

    /// A publisher of `spec`.
    pub fn publisher<M: RosMessage + ros2_client::Message>(
        &mut self,
        spec: &TopicSpec<M>,
    ) -> Result<Publisher<M>, NodeError> {
        let topic = self.topic(spec)?;
        self.node
            .create_publisher::<M>(&topic, Some(qos::profile(spec.qos)))
            .map_err(dds_error(spec.name))
    }

    /// A subscription to `spec`.
    pub fn subscription<M: RosMessage + ros2_client::Message + 'static>(
        &mut self,
        spec: &TopicSpec<M>,
    ) -> Result<Subscription<M>, NodeError> {
        let topic = self.topic(spec)?;
        self.node
            .create_subscription::<M>(&topic, Some(qos::profile(spec.qos)))
            .map_err(dds_error(spec.name))
    }
}

/// The node's publishers, one per published topic of the table.
pub(crate) struct Publishers {
    pub leg_force: Publisher<WrenchStamped>,
    pub com_odom: Publisher<Odometry>,
    pub gait_state: Publisher<GaitState>,
    pub gait_events: Publisher<GaitEvent>,
    pub diagnostics: Publisher<DiagnosticArray>,
    pub tf: Publisher<TFMessage>,
}

impl Publishers {
    pub fn create(f: &mut TopicFactory<'_>) -> Result<Self, NodeError> {
        Ok(Self {
            leg_force: f.publisher(&topics::LEG_FORCE)?,
            com_odom: f.publisher(&topics::COM_ODOM)?,
            gait_state: f.publisher(&topics::GAIT_STATE)?,
            gait_events: f.publisher(&topics::GAIT_EVENTS)?,
            diagnostics: f.publisher(&topics::DIAGNOSTICS)?,
            tf: f.publisher(&topics::TF)?,
        })
    }
}

/// Publishes what the drain hands it while the node is active (always, for a plain node; a
/// managed node from `activate` to `deactivate`); a failed publish is counted, never fatal.
pub(crate) struct DdsSink {
    pubs: Publishers,
    counters: Arc<IoCounters>,
    log: Logger,
    active: Arc<AtomicBool>,
    /// Whether a publish error was logged: the first one is, with its cause (the count is in
    /// the summary and `/diagnostics`), so a failing writer is explained once, not per tick.
    error_logged: bool,
}

impl DdsSink {
    fn count_error<T, E: std::fmt::Debug>(&mut self, r: Result<T, E>) {
        if let Err(e) = r {
            self.counters.publish_errors.fetch_add(1, Ordering::Relaxed);
            if !self.error_logged {
                self.error_logged = true;
                let mut why = format!("{e:?}");
                why.truncate(300);
                self.log.log(
                    LogLevel::Warn,
                    &format!("a publish failed (logged once; counted as publish_errors): {why}"),
                );
            }
        }
    }

    fn active(&self) -> bool {
        self.active.load(Ordering::Acquire)
    }
}

impl TelemetrySink for DdsSink {
    type Error = std::convert::Infallible;

    fn tick(&mut self, m: TickMessages) -> Result<(), Self::Error> {
        if !self.active() {
            return Ok(());
        }
        if let Some(tf) = m.tf {
            self.count_error(self.pubs.tf.publish(tf));
        }
        self.count_error(self.pubs.leg_force.publish(m.leg_force));
        self.count_error(self.pubs.com_odom.publish(m.com_odom));
        self.count_error(self.pubs.gait_state.publish(m.gait_state));
        Ok(())
    }

    fn event(
        &mut self,
        record: &EventRecord,
        message: Option<(Stamp, GaitEvent)>,
    ) -> Result<(), Self::Error> {
        if let Some(fault) = record.fault {
            self.log.log(
                LogLevel::Warn,
                &format!(
                    "FALL at t = {:.6} s: {}; reset to the limit cycle",
                    record.event.t,
                    fault.describe()
                ),
            );
        }
        if let Some((_, m)) = message
            && self.active()
        {
            self.count_error(self.pubs.gait_events.publish(m));
        }
        Ok(())
    }

    fn diagnostics(&mut self, _: Stamp, m: DiagnosticArray) -> Result<(), Self::Error> {
        if self.active() {
            self.count_error(self.pubs.diagnostics.publish(m));
        }
        Ok(())
    }

    fn withheld(&mut self, _: f64, why: Withheld) -> Result<(), Self::Error> {
        if why == Withheld::NonFinite {
            self.counters.non_finite.fetch_add(1, Ordering::Relaxed);
        }
        Ok(())
    }
}

/// The publishing thread: runs each tick itself at its deadline while the loop is shared with
/// it ([`SharedLoop::turn`]), or else wakes when the loop has queued a batch ([`WakeWaiter`]:
/// on its own timer at the loop's next deadline, or on the loop's signal) or every 100 ms;
/// then re-sends command slots that were full, and drains the loop's queues into the DDS sink.
pub(crate) struct PublishLoop {
    pub sink: DdsSink,
    pub drain: Drain,
    pub control: Arc<Mutex<Control>>,
    pub wake: WakeWaiter,
    pub shared: Arc<SharedLoop>,
    pub stop: Arc<AtomicBool>,
}

impl PublishLoop {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        pubs: Publishers,
        drain: Drain,
        counters: Arc<IoCounters>,
        log: Logger,
        active: Arc<AtomicBool>,
        control: Arc<Mutex<Control>>,
        wake: WakeWaiter,
        shared: Arc<SharedLoop>,
        stop: Arc<AtomicBool>,
    ) -> Self {
        Self {
            sink: DdsSink {
                pubs,
                counters,
                log,
                active,
                error_logged: false,
            },
            drain,
            control,
            wake,
            shared,
            stop,
        }
    }

    /// Runs until the stop flag is set; returns the run's summary and the publishers (a
    /// managed node configured again publishes on the same ones).
    pub fn run(mut self) -> (Summary, Publishers) {
        let mut settings = DrainSettings {
            frame: String::new(),
            publish_tf: false,
            regulating: false,
            feedback: None,
        };
        // This thread sleeps to the loop's deadlines: its turns in the shared loop, or the
        // deadline plus `rt::wake`'s lead.
        crate::rt::clock::precise_timer_slack();
        while !self.stop.load(Ordering::Relaxed) {
            if !self.shared.turn() {
                let (drain, shared) = (&self.drain, &self.shared);
                // A loop started in `shared` is a reason to stop waiting too: its turns begin.
                self.wake.wait(
                    || drain.queued() || shared.is_running(),
                    std::time::Duration::from_millis(100),
                );
            }
            {
                let mut c = lock(&self.control);
                c.flush();
                // Read at every wake-up (a parameter may have changed), the frame copied only
                // when it did: no allocation per tick.
                if settings.frame != c.config.world_frame {
                    settings.frame.clone_from(&c.config.world_frame);
                }
                settings.publish_tf = c.config.publish_tf;
                settings.regulating = c.regulating();
                settings.feedback = Some(c.config.feedback.mode);
            }
            let Ok(()) = self.drain.drain(&mut self.sink, &settings);
        }
        (self.drain.summary(), self.sink.pubs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_resolve_against_the_namespace() {
        assert_eq!(resolve("/", "leg_force"), "/leg_force");
        assert_eq!(resolve("/robot", "leg_force"), "/robot/leg_force");
        assert_eq!(resolve("/robot", "/diagnostics"), "/diagnostics");
    }
}
