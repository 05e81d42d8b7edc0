//! What runs between `configure` and `cleanup`: the loop state and its hand-offs, the
//! publishing thread, the worker, and the measured-state input; and the loop thread between
//! `activate` and `deactivate`. A plain node configures and activates at start-up and cleans
//! up at exit; a managed node (`-p lifecycle:=true`) does each when a client asks.
//!
//! Deactivating parks the loop: its thread is joined and its state kept, and `activate` starts
//! it again on a clock that resumes at the parked loop time, so no tick is skipped and none is
//! caught up. Publishing is gated at the sink: nothing is published while inactive.

use std::sync::atomic::{AtomicBool, AtomicI64, Ordering};
use std::sync::{Arc, Mutex, mpsc};
use std::thread::JoinHandle;

use ros2_client::ros2::LogLevel;

use super::control::{Control, Job};
use super::dds::{PublishLoop, Publishers};
use super::lock;
use super::log::{Logger, Rejections, WarnLimiter};
use super::measured::MeasuredInput;
use super::worker;
use crate::ros::msg::nav_msgs::Odometry;
use crate::rt::clock::system_time_ns;
use crate::rt::shared::SharedLoop;
use crate::rt::wake::{WakeNotifier, wake_pair};
use crate::rt::{
    Capacities, ResetPoint, RtCore, RtOptions, RtThread, SimClockFeed, SteadyClock, Target, rt_pair,
};
use crate::telemetry::{Drain, IoCounters, StampOrigin, Summary, Timebase};

/// Where the loop's time comes from.
#[derive(Clone)]
pub(crate) enum TimeSource {
    /// The steady clock; the shared value is the system time at loop time 0 (for stamps).
    Steady(Arc<AtomicI64>),
    /// `/clock` (`use_sim_time`).
    Sim(SimClockFeed),
}

impl TimeSource {
    fn stamp_origin(&self) -> StampOrigin {
        match self {
            TimeSource::Steady(o) => StampOrigin::Shared(o.clone()),
            TimeSource::Sim(feed) => StampOrigin::Sim(feed.clone()),
        }
    }
}

/// What the engine shares with the rest of the node.
pub(crate) struct Shared {
    pub control: Arc<Mutex<Control>>,
    pub counters: Arc<IoCounters>,
    pub rejections: Arc<Rejections>,
    pub time: TimeSource,
    pub hardware_id: String,
    pub min_level: u8,
}

/// A configured engine.
struct Configured {
    parked: Option<RtCore>,
    running: Option<RtThread>,
    publisher: (JoinHandle<(Summary, Publishers)>, Arc<AtomicBool>),
    worker: (JoinHandle<mpsc::Receiver<Job>>, Arc<AtomicBool>),
    measured: MeasuredInput,
    notifier: WakeNotifier,
    /// The loop as the publishing thread shares it (used at `realtime_priority` 0, steady clock).
    shared: Arc<SharedLoop>,
    options: RtOptions,
}

/// The node's engine: unconfigured (the publishers and the job queue kept idle) or configured.
pub(crate) struct Engine {
    shared: Shared,
    idle: Option<(Publishers, mpsc::Receiver<Job>)>,
    configured: Option<Configured>,
    active: Arc<AtomicBool>,
    /// The summary of the last configured period (the node prints it at exit).
    pub summary: Summary,
}

impl Engine {
    /// An unconfigured engine.
    pub fn new(shared: Shared, pubs: Publishers, jobs: mpsc::Receiver<Job>) -> Self {
        Self {
            shared,
            idle: Some((pubs, jobs)),
            configured: None,
            active: Arc::new(AtomicBool::new(false)),
            summary: Summary::default(),
        }
    }

    fn logger(&self, node: &ros2_client::Node) -> Logger {
        Logger::new(node, self.shared.min_level)
    }

    /// Whether configured (between `configure` and `cleanup`).
    pub fn is_configured(&self) -> bool {
        self.configured.is_some()
    }

    /// Whether the loop runs.
    pub fn is_active(&self) -> bool {
        self.configured
            .as_ref()
            .is_some_and(|c| c.running.is_some())
    }

    /// Builds the loop at the limit cycle of the current parameters and starts the publishing
    /// and worker threads (nothing is published yet).
    pub fn configure(&mut self, node: &ros2_client::Node) -> Result<(), ConfigureError> {
        if self.configured.is_some() {
            return Err(ConfigureError::Refused("configured already".into()));
        }
        let config = lock(&self.shared.control).config.clone();
        let start = ResetPoint::limit_cycle(config.model).map_err(|e| {
            ConfigureError::Refused(format!("no limit cycle for the configured parameters: {e}"))
        })?;
        let (core, io) = rt_pair(start, start.speed, config.rate_hz, Capacities::default())
            .map_err(|e| ConfigureError::Refused(e.to_string()))?;
        let (notifier, waiter) = wake_pair((1e9 / config.rate_hz).round() as i64)
            .map_err(|e| ConfigureError::Fatal(format!("eventfd: {e}")))?;
        // A thread the OS refuses to create takes the publishers or the job queue with it: the
        // engine cannot be configured again, and the error says so.
        let Some((pubs, jobs)) = self.idle.take() else {
            return Err(ConfigureError::Fatal(
                "the engine cannot be configured: a node thread failed before".into(),
            ));
        };
        {
            let mut c = lock(&self.shared.control);
            c.targets = io.targets;
            c.resets = io.resets;
            c.speed_request = None;
            c.yaw_rate_request = 0.0;
            c.target = Target::fixed(config.model, start.speed);
            c.send_target();
            // The heading controller of the start gait, so that the template holds its line
            // from the start (built by the worker; pure VBLA until then).
            c.submit(config.model, None, false);
        }
        let origin = self.shared.time.stamp_origin();
        let drain = Drain::new(
            io.samples,
            io.events,
            io.stats,
            self.shared.counters.clone(),
            Timebase::Live(origin.clone()),
            config.rate_hz,
            self.shared.hardware_id.clone(),
        );
        let pub_stop = Arc::new(AtomicBool::new(false));
        let shared = Arc::new(SharedLoop::default());
        let publisher = PublishLoop::new(
            pubs,
            drain,
            self.shared.counters.clone(),
            self.logger(node),
            self.active.clone(),
            self.shared.control.clone(),
            waiter,
            shared.clone(),
            pub_stop.clone(),
        );
        let lc_stop = Arc::new(AtomicBool::new(false));
        let lc_thread = worker::spawn(
            jobs,
            self.shared.control.clone(),
            self.shared.rejections.clone(),
            self.logger(node),
            lc_stop.clone(),
        )
        .map_err(|e| fatal("qg-lc", e))?;
        let pub_thread = std::thread::Builder::new()
            .name("qg-pub".into())
            .spawn(move || publisher.run())
            .map_err(|e| fatal("qg-pub", e))?;
        let measured = MeasuredInput {
            queue: io.measured,
            origin,
            control: self.shared.control.clone(),
            counters: self.shared.counters.clone(),
            warnings: WarnLimiter::new(self.logger(node)),
            last_t: None,
        };
        self.configured = Some(Configured {
            parked: Some(core),
            running: None,
            publisher: (pub_thread, pub_stop),
            worker: (lc_thread, lc_stop),
            measured,
            notifier,
            shared,
            options: RtOptions {
                priority: config.realtime_priority,
                lock_memory: config.lock_memory,
            },
        });
        Ok(())
    }

    /// Starts the loop thread where the loop was parked, and publishing.
    pub fn activate(&mut self, log: &Logger) -> Result<(), String> {
        let c = self.configured.as_mut().ok_or("not configured")?;
        let core = c.parked.take().ok_or("already active")?;
        let loop_ns = core.deadline_ns(core.next_tick());
        let wake = c.notifier.clone();
        let spawned = match &self.shared.time {
            TimeSource::Steady(origin) => {
                // The clock and the stamps' origin start on the loop thread after its
                // real-time settings (mlockall can take tens of ms), not before.
                let origin = origin.clone();
                let make_clock = move || {
                    origin.store(system_time_ns() - loop_ns, Ordering::Release);
                    SteadyClock::resumed_at(loop_ns)
                };
                if c.options.priority == 0 {
                    // No real-time loop to keep apart from DDS: one wake-up a tick (rt::shared).
                    RtThread::spawn_shared(
                        core,
                        make_clock,
                        c.options,
                        c.shared.clone(),
                        Some(wake),
                    )
                } else {
                    RtThread::spawn_with(core, make_clock, c.options, Some(wake))
                }
            }
            TimeSource::Sim(feed) => {
                if loop_ns > 0 {
                    feed.rebase(loop_ns);
                }
                RtThread::spawn(core, feed.clock(), c.options, Some(wake))
            }
        };
        let (thread, warnings) = spawned.map_err(|e| format!("qg-rt thread: {e}"))?;
        for w in &warnings {
            log.log(LogLevel::Warn, w);
        }
        c.running = Some(thread);
        self.active.store(true, Ordering::Release);
        Ok(())
    }

    /// Stops publishing and parks the loop (its state kept).
    pub fn deactivate(&mut self) -> Result<(), String> {
        self.active.store(false, Ordering::Release);
        let c = self.configured.as_mut().ok_or("not configured")?;
        let thread = c.running.take().ok_or("not active")?;
        let core = thread.join().ok_or("the loop thread failed")?;
        c.parked = Some(core);
        Ok(())
    }

    /// Stops the threads and drops the loop; the engine is unconfigured again.
    pub fn cleanup(&mut self) -> Result<(), String> {
        if self.is_active() {
            self.deactivate()?;
        }
        let c = self.configured.take().ok_or("not configured")?;
        drop(c.parked);
        c.publisher.1.store(true, Ordering::Relaxed);
        c.worker.1.store(true, Ordering::Relaxed);
        let published = c.publisher.0.join();
        let jobs = c.worker.0.join();
        match (published, jobs) {
            (Ok((summary, pubs)), Ok(jobs)) => {
                self.summary = summary;
                self.idle = Some((pubs, jobs));
                Ok(())
            }
            _ => Err("a node thread failed".into()),
        }
    }

    /// One measured odometry message (ignored unless configured).
    pub fn measured(&mut self, m: &Odometry) {
        if let Some(c) = &mut self.configured {
            c.measured.take(m);
        }
    }
}

/// A configure error that leaves nothing to retry with.
pub(crate) enum ConfigureError {
    /// The parameters cannot run (no limit cycle): the engine stays unconfigured.
    Refused(String),
    /// The OS refused a resource (a thread, an eventfd).
    Fatal(String),
}

impl std::fmt::Display for ConfigureError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ConfigureError::Refused(e) | ConfigureError::Fatal(e) => f.write_str(e),
        }
    }
}

fn fatal(thread: &str, e: std::io::Error) -> ConfigureError {
    ConfigureError::Fatal(format!("{thread} thread: {e}"))
}
