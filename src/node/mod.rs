//! The ROS 2 node (feature `ros`): the real-time loop of [`crate::rt`] on DDS via ros2-client.
//!
//! Threads: the loop (`qg-rt`, no DDS, no lock), the publisher (`qg-pub`: drains the loop's
//! queues and writes every topic), the analysis worker (`qg-lc`, off the loop: Newton shooting
//! for each new parameter set, and the speed controller for each `cmd_vel`), the smol executor
//! running the Spinner (discovery, parameter services, rosout), and the main thread taking
//! `cmd_vel`, `cmd_amplitude` and `/clock`.
//!
//! Speed regulation: an accepted `cmd_vel` asks the worker for a [`SpeedController`] (the
//! feed-forward δ(v_c) and the linearized apex map, tens of ms); the worker hands it to the loop
//! in the [`Target`] slot, and the loop sets δ from it at every apex. A target that δ cannot
//! reach is rejected (counted, warned) and the gait keeps what it runs. A δ command
//! (`cmd_amplitude` or the `amplitude` parameter) turns regulation off until the next `cmd_vel`.
//!
//! Topics (names relative to the node's namespace, remappable; QoS in [`qos`]):
//! `leg_force` (WrenchStamped), `com_odom` (Odometry), `gait_state`, `gait_events`,
//! `/diagnostics` (1 Hz), optional `/tf`; subscriptions `cmd_vel`, `cmd_amplitude`, `/clock`.

mod args;
pub mod config;
mod publish;
pub mod qos;

use std::net::Ipv4Addr;
use std::os::fd::OwnedFd;
use std::pin::pin;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, mpsc};
use std::time::{Duration, Instant};

use futures::{FutureExt, StreamExt};
use ros2_client::dds::rustdds::DomainParticipantBuilder;
use ros2_client::ros2::LogLevel;
use ros2_client::{
    Context, ContextOptions, MessageTypeName, Name, NodeLoggingHandle, NodeName, NodeOptions,
    RosoutRaw,
};

use crate::analysis::regulation::SpeedController;
use crate::model::running::RunningParams;
use crate::ros::RosMessage;
use crate::ros::msg::diagnostic_msgs::DiagnosticArray;
use crate::ros::msg::geometry_msgs::{Twist, WrenchStamped};
use crate::ros::msg::nav_msgs::Odometry;
use crate::ros::msg::quartic_gait::{GaitEvent, GaitState};
use crate::ros::msg::rosgraph_msgs::Clock;
use crate::ros::msg::std_msgs::Float64;
use crate::ros::msg::tf2_msgs::TFMessage;
use crate::rt::handoff::SlotWriter;
use crate::rt::{
    Capacities, ResetPoint, RtOptions, RtThread, SimClock, SteadyClock, Target, check_amplitude,
    check_speed, rt_pair,
};

pub use self::args::Startup;
pub use self::config::NodeConfig;
pub use self::publish::Summary;

impl ros2_client::Message for WrenchStamped {}
impl ros2_client::Message for Odometry {}
impl ros2_client::Message for GaitState {}
impl ros2_client::Message for GaitEvent {}
impl ros2_client::Message for DiagnosticArray {}
impl ros2_client::Message for TFMessage {}
impl ros2_client::Message for Twist {}
impl ros2_client::Message for Float64 {}
impl ros2_client::Message for Clock {}

/// Default node name.
pub const NODE_NAME: &str = "quartic_gait";

/// Why the node did not start or stopped.
#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    /// Bad command line, parameter file or parameter value (exit code 2).
    #[error("{0}")]
    Config(String),
    /// The model has no limit cycle for these parameters (exit code 2).
    #[error("no limit cycle for the configured parameters: {0}")]
    NoLimitCycle(String),
    /// DDS or node creation failed (exit code 1).
    #[error("DDS: {0}")]
    Dds(String),
    /// An OS call failed (exit code 1).
    #[error("{0}")]
    Io(#[from] std::io::Error),
}

impl NodeError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            NodeError::Config(_) | NodeError::NoLimitCycle(_) => 2,
            NodeError::Dds(_) | NodeError::Io(_) => 1,
        }
    }
}

fn dds<E: std::fmt::Debug>(what: &str) -> impl FnOnce(E) -> NodeError + '_ {
    move |e| NodeError::Dds(format!("{what}: {e:?}"))
}

/// Locks a non-RT mutex, ignoring poisoning (the data stays usable).
pub(crate) fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// Counters of the I/O side.
#[derive(Debug, Default)]
pub(crate) struct Counters {
    /// Rejected commands (NaN, inf, negative, out of range, δ ≤ α).
    pub rejected: AtomicU64,
    /// Publish calls that failed.
    pub publish_errors: AtomicU64,
    /// Samples not published because a number was not finite.
    pub non_finite: AtomicU64,
}

/// Work for the analysis thread (the latest submitted wins).
#[derive(Clone, Copy, Debug)]
struct Job {
    /// Number of the submission; a result is applied only if no newer job was submitted.
    generation: u64,
    /// The model parameters.
    params: RunningParams,
    /// `Some(v)`: build a speed controller for v; `None`: the limit cycle of `params`.
    speed: Option<f64>,
    /// Whether a `cmd_vel` asked for it (a failure is then a rejected command).
    from_cmd_vel: bool,
}

/// The non-RT command state: what the loop should run, and the writers of its slots.
pub(crate) struct Control {
    pub config: NodeConfig,
    target: Target,
    /// The speed regulation asked for (the latest accepted `cmd_vel`; `None` after a δ command);
    /// the loop runs it once the worker has built its controller.
    speed_request: Option<f64>,
    generation: u64,
    targets: SlotWriter<Target>,
    resets: SlotWriter<ResetPoint>,
    jobs: mpsc::Sender<Job>,
}

impl Control {
    /// Re-sends values the full slots kept back.
    pub fn flush(&mut self) {
        self.targets.flush();
        self.resets.flush();
    }

    /// Whether the loop runs under the speed controller.
    pub fn regulating(&self) -> bool {
        self.target.controller.is_some()
    }

    fn send_target(&mut self) {
        self.targets.write(self.target);
    }

    fn submit(&mut self, params: RunningParams, speed: Option<f64>, from_cmd_vel: bool) {
        self.generation += 1;
        let _ = self.jobs.send(Job {
            generation: self.generation,
            params,
            speed,
            from_cmd_vel,
        });
    }

    /// Applies a validated configuration change. A new δ turns speed regulation off; other new
    /// model parameters under regulation rebuild the controller for them (the current one runs
    /// until then).
    fn apply(&mut self, new: NodeConfig) {
        if new.model != self.config.model {
            if new.model.amplitude != self.config.model.amplitude {
                self.speed_request = None;
            }
            match self.speed_request {
                Some(v) => self.submit(new.model, Some(v), false),
                None => {
                    self.target = Target::fixed(new.model, self.target.commanded_speed);
                    self.send_target();
                    self.submit(new.model, None, false);
                }
            }
        }
        self.config = new;
    }

    /// An accepted `cmd_amplitude`: δ fixed from the next apex, speed regulation off (also when
    /// δ equals the configured one, and a controller still being built is discarded).
    fn command_amplitude(&mut self, params: RunningParams) {
        self.speed_request = None;
        self.target = Target::fixed(params, self.target.commanded_speed);
        self.send_target();
        self.submit(params, None, false);
        self.config.model = params;
    }

    /// An accepted `cmd_vel` speed: asks the worker for a controller.
    fn request_speed(&mut self, v: f64) {
        if self.speed_request == Some(v) {
            return;
        }
        self.speed_request = Some(v);
        self.submit(self.config.model, Some(v), true);
    }
}

/// Rejected commands: counted, and warned about on `/rosout` at most once a second (with the
/// count of the others), from any thread.
pub(crate) struct Rejections {
    counters: Arc<Counters>,
    inner: Mutex<RejectLog>,
}

struct RejectLog {
    log: Logger,
    last_warn: Option<Instant>,
    suppressed: u64,
}

impl Rejections {
    fn new(counters: Arc<Counters>, log: Logger) -> Self {
        Self {
            counters,
            inner: Mutex::new(RejectLog {
                log,
                last_warn: None,
                suppressed: 0,
            }),
        }
    }

    fn reject(&self, topic: &str, why: &str) {
        self.counters.rejected.fetch_add(1, Ordering::Relaxed);
        let mut r = lock(&self.inner);
        let now = Instant::now();
        if r.last_warn
            .is_some_and(|t| now.duration_since(t) < Duration::from_secs(1))
        {
            r.suppressed += 1;
            return;
        }
        let more = if r.suppressed > 0 {
            format!(" ({} more rejected since the last warning)", r.suppressed)
        } else {
            String::new()
        };
        r.log.log(
            LogLevel::Warn,
            &format!("rejected {topic} command: {why}{more}"),
        );
        r.last_warn = Some(now);
        r.suppressed = 0;
    }
}

/// One job of the analysis thread: computes without the lock, then applies the result if no
/// newer job was submitted meanwhile.
fn run_job(job: Job, control: &Mutex<Control>, rejections: &Rejections, log: &Logger) {
    let current = |c: &Control| c.generation == job.generation;
    if let Some(v) = job.speed {
        match SpeedController::new(&job.params, v) {
            Ok(ctl) => {
                let mut c = lock(control);
                if current(&c) {
                    c.target = Target::regulated(ctl);
                    c.send_target();
                    c.resets.write(ResetPoint::of_controller(&ctl));
                    drop(c);
                    log.log(
                        LogLevel::Info,
                        &format!(
                            "speed regulation at {v} m/s: feed-forward δ = {:.5} m, d(ẋ*)/dδ = {:.3} m/s per m",
                            ctl.gait().params.amplitude,
                            ctl.gait().sensitivity[0]
                        ),
                    );
                }
                return;
            }
            Err(e) if job.from_cmd_vel => {
                rejections.reject(
                    "cmd_vel",
                    &format!("{e}; the gait keeps its current amplitude"),
                );
                let mut c = lock(control);
                if current(&c) {
                    // Back to what the loop runs.
                    c.speed_request = c.target.controller.map(|k| k.commanded());
                }
                return;
            }
            Err(e) => {
                let mut c = lock(control);
                if !current(&c) {
                    return;
                }
                c.speed_request = None;
                c.target = Target::fixed(job.params, c.target.commanded_speed);
                c.send_target();
                drop(c);
                log.log(
                    LogLevel::Warn,
                    &format!(
                        "speed regulation at {v} m/s is not possible with the new parameters ({e}); running them at their amplitude, regulation off"
                    ),
                );
            }
        }
    }
    match ResetPoint::limit_cycle(job.params) {
        Ok(point) => {
            let mut c = lock(control);
            c.resets.write(point);
            if current(&c) && !c.regulating() {
                c.target.commanded_speed = point.speed;
                c.send_target();
            }
        }
        Err(e) => log.log(
            LogLevel::Warn,
            &format!(
                "no limit cycle for the new parameters ({e}); a fall would reset to the previous one"
            ),
        ),
    }
}

/// Logs to `/rosout` and stderr (stdout logs in rcl), from any thread.
pub(crate) struct Logger {
    handle: NodeLoggingHandle,
    min_level: u8,
}

impl Logger {
    fn new(node: &ros2_client::Node, min_level: u8) -> Self {
        Self {
            handle: node.logging_handle(),
            min_level,
        }
    }

    /// Logs `msg` at `level` if at or above the `--log-level`.
    pub fn log(&self, level: LogLevel, msg: &str) {
        let l = level as u8;
        if l < self.min_level {
            return;
        }
        eprintln!("[{}] [{}]: {msg}", level_name(l), self.handle.base_name());
        self.handle.rosout_raw(
            ros2_client::builtin_interfaces::Time::now(),
            level,
            self.handle.base_name(),
            msg,
            file!(),
            "quartic_gait_node",
            line!(),
        );
    }
}

fn level_name(l: u8) -> &'static str {
    match l {
        0..=10 => "DEBUG",
        11..=20 => "INFO",
        21..=30 => "WARN",
        31..=40 => "ERROR",
        _ => "FATAL",
    }
}

/// What `ROS_DOMAIN_ID`, `ROS_LOCALHOST_ONLY` and `ROS_AUTOMATIC_DISCOVERY_RANGE` say.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DdsEnv {
    /// DDS domain (0–232).
    pub domain_id: u16,
    /// Loopback-only participant.
    pub localhost_only: bool,
}

impl DdsEnv {
    /// Reads the environment; a malformed `ROS_DOMAIN_ID` is an error.
    pub fn from_env() -> Result<Self, NodeError> {
        Self::from_vars(|k| std::env::var(k).ok())
    }

    /// Reads the variables through `get` (testable).
    pub fn from_vars(get: impl Fn(&str) -> Option<String>) -> Result<Self, NodeError> {
        let domain_id = match get("ROS_DOMAIN_ID").map(|s| s.trim().to_string()) {
            None => 0,
            Some(s) if s.is_empty() => 0,
            Some(s) => match s.parse::<u16>() {
                Ok(d) if d <= 232 => d,
                _ => {
                    return Err(NodeError::Config(format!(
                        "ROS_DOMAIN_ID={s:?} is invalid: must be an integer in [0, 232]"
                    )));
                }
            },
        };
        let localhost_only = get("ROS_LOCALHOST_ONLY").is_some_and(|v| v.trim() == "1")
            || get("ROS_AUTOMATIC_DISCOVERY_RANGE")
                .is_some_and(|v| v.trim().eq_ignore_ascii_case("LOCALHOST"));
        Ok(Self {
            domain_id,
            localhost_only,
        })
    }
}

/// Resolves a topic name against the namespace (`leg_force` → `/ns/leg_force`).
fn resolve(namespace: &str, name: &str) -> String {
    if name.starts_with('/') {
        name.to_string()
    } else {
        format!("{}/{}", namespace.trim_end_matches('/'), name)
    }
}

fn type_name<M: RosMessage>() -> MessageTypeName {
    MessageTypeName::new(M::PACKAGE, M::NAME)
}

/// Runs the node with the process arguments (after the program name) until SIGINT/SIGTERM.
pub fn run(argv: &[String]) -> Result<Summary, NodeError> {
    let startup = args::startup(argv)?;
    let env = DdsEnv::from_env()?;
    run_with(startup, env)
}

/// Runs the node with a parsed start-up and DDS environment.
pub fn run_with(startup: Startup, env: DdsEnv) -> Result<Summary, NodeError> {
    let config = startup.config.clone();
    let start = ResetPoint::limit_cycle(config.model)
        .map_err(|e| NodeError::NoLimitCycle(e.to_string()))?;

    let ctx = if env.localhost_only {
        let dp = DomainParticipantBuilder::new(env.domain_id)
            .with_only_networks([Ipv4Addr::LOCALHOST])
            .build()
            .map_err(dds("participant"))?;
        Context::from_domain_participant(dp).map_err(dds("context"))?
    } else {
        Context::with_options(ContextOptions::new().domain_id(env.domain_id))
            .map_err(dds("context"))?
    };

    let (core, io) = rt_pair(start, start.speed, config.rate_hz, Capacities::default())
        .map_err(|e| NodeError::Config(e.to_string()))?;
    let (job_tx, job_rx) = mpsc::channel::<Job>();
    let control = Arc::new(Mutex::new(Control {
        config: config.clone(),
        target: Target::fixed(config.model, start.speed),
        speed_request: None,
        generation: 0,
        targets: io.targets,
        resets: io.resets,
        jobs: job_tx,
    }));

    let mut options = NodeOptions::new()
        .enable_rosout(true)
        .start_parameter_services(true);
    for (name, value) in config.values() {
        options = options.declare_parameter(name, value);
    }
    let c_val = control.clone();
    let c_set = control.clone();
    options = options
        .parameter_validator(Box::new(move |name, value| {
            lock(&c_val)
                .config
                .with_at_run_time(name, value)
                .map(|_| ())
        }))
        .parameter_set_action(Box::new(move |name, value| {
            let mut c = lock(&c_set);
            let new = c.config.with_at_run_time(name, value)?;
            c.apply(new);
            Ok(())
        }));
    let node_name = NodeName::new(&startup.namespace, &startup.node_name)
        .map_err(|e| NodeError::Config(format!("node name: {e:?}")))?;
    let mut node = ctx.new_node(node_name, options).map_err(dds("node"))?;
    let min_level = startup.log_level;
    let log = Logger::new(&node, min_level);

    let topic_name = |rel: &str| -> Result<Name, NodeError> {
        let full = startup.remap(&resolve(&startup.namespace, rel));
        Name::parse(&full).map_err(|e| NodeError::Config(format!("topic name {full:?}: {e:?}")))
    };
    macro_rules! publisher {
        ($ty:ty, $name:expr, $qos:expr) => {{
            let qos = $qos;
            let topic = node
                .create_topic(&topic_name($name)?, type_name::<$ty>(), &qos)
                .map_err(dds($name))?;
            node.create_publisher::<$ty>(&topic, Some(qos))
                .map_err(dds($name))?
        }};
    }
    macro_rules! subscription {
        ($ty:ty, $name:expr, $qos:expr) => {{
            let qos = $qos;
            let topic = node
                .create_topic(&topic_name($name)?, type_name::<$ty>(), &qos)
                .map_err(dds($name))?;
            node.create_subscription::<$ty>(&topic, Some(qos))
                .map_err(dds($name))?
        }};
    }
    let pubs = publish::Publishers {
        leg_force: publisher!(WrenchStamped, "leg_force", qos::stream()),
        com_odom: publisher!(Odometry, "com_odom", qos::stream()),
        gait_state: publisher!(GaitState, "gait_state", qos::stream()),
        gait_events: publisher!(GaitEvent, "gait_events", qos::events()),
        diagnostics: publisher!(DiagnosticArray, "/diagnostics", qos::diagnostics()),
        tf: publisher!(TFMessage, "/tf", qos::tf()),
    };
    let cmd_vel = subscription!(Twist, "cmd_vel", qos::commands());
    let cmd_amplitude = subscription!(Float64, "cmd_amplitude", qos::commands());
    let clock_sub = subscription!(Clock, "/clock", qos::clock());

    let stop = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(sig, stop.clone())?;
    }
    let spinner = node.spinner().map_err(dds("spinner"))?;
    let spin_task = smol::spawn(spinner.spin());

    // The loop thread and its clock.
    let wake_rx: OwnedFd = rustix::event::eventfd(
        0,
        rustix::event::EventfdFlags::CLOEXEC | rustix::event::EventfdFlags::NONBLOCK,
    )
    .map_err(std::io::Error::from)?;
    let wake_tx = rustix::io::dup(&wake_rx).map_err(std::io::Error::from)?;
    let rt_opts = RtOptions {
        priority: config.realtime_priority,
        lock_memory: config.lock_memory,
    };
    let (sim_feed, origin, rt_thread, warnings) = if config.use_sim_time {
        let (clock, feed) = SimClock::new();
        let (t, w) = RtThread::spawn(core, clock, rt_opts, Some(wake_tx))?;
        (Some(feed.clone()), publish::StampOrigin::Sim(feed), t, w)
    } else {
        // Stamps: the system time when the loop's steady clock starts, plus k / rate_hz.
        let clock = SteadyClock::start();
        let origin = crate::rt::clock::system_time_ns();
        let (t, w) = RtThread::spawn(core, clock, rt_opts, Some(wake_tx))?;
        (None, publish::StampOrigin::Fixed(origin), t, w)
    };
    for w in &warnings {
        log.log(LogLevel::Warn, w);
    }

    let counters = Arc::new(Counters::default());
    let rejections = Arc::new(Rejections::new(
        counters.clone(),
        Logger::new(&node, min_level),
    ));
    let stats = io.stats.clone();
    let publisher = publish::PublishLoop {
        pubs,
        samples: io.samples,
        events: io.events,
        stats: stats.clone(),
        counters: counters.clone(),
        control: control.clone(),
        origin,
        log: Logger::new(&node, min_level),
        wake: wake_rx,
        stop: stop.clone(),
        hardware_id: node.fully_qualified_name(),
        rate_hz: config.rate_hz,
    };
    let pub_thread = std::thread::Builder::new()
        .name("qg-pub".into())
        .spawn(move || publisher.run())?;

    // Limit cycles and speed controllers, off the loop: the latest request wins.
    let lc_control = control.clone();
    let lc_log = Logger::new(&node, min_level);
    let lc_rejections = rejections.clone();
    let lc_stop = stop.clone();
    let lc_thread = std::thread::Builder::new()
        .name("qg-lc".into())
        .spawn(move || {
            while !lc_stop.load(Ordering::Relaxed) {
                let Ok(mut job) = job_rx.recv_timeout(Duration::from_millis(100)) else {
                    continue;
                };
                while let Ok(newer) = job_rx.try_recv() {
                    job = newer;
                }
                run_job(job, &lc_control, &lc_rejections, &lc_log);
            }
        })?;

    log.log(
        LogLevel::Info,
        &format!(
            "running at {} Hz on domain {}{}; limit cycle: apex speed {:.4} m/s, height {:.4} m",
            config.rate_hz,
            env.domain_id,
            if env.localhost_only {
                " (localhost only)"
            } else {
                ""
            },
            start.speed,
            start.height
        ),
    );

    let commands = Commands {
        control: control.clone(),
        rejections,
    };
    smol::block_on(async {
        let mut vel = pin!(cmd_vel.async_stream());
        let mut amp = pin!(cmd_amplitude.async_stream());
        let mut clk = pin!(clock_sub.async_stream());
        let mut ticker = smol::Timer::interval(Duration::from_millis(100));
        loop {
            futures::select! {
                m = vel.select_next_some() => {
                    if let Ok((m, _)) = m { commands.speed(m.linear.x); }
                }
                m = amp.select_next_some() => {
                    if let Ok((m, _)) = m { commands.amplitude(m.data); }
                }
                m = clk.select_next_some() => {
                    if let (Ok((m, _)), Some(feed)) = (m, &sim_feed) { feed.set(m.clock.as_nanos()); }
                }
                _ = ticker.next().fuse() => {
                    if stop.load(Ordering::Relaxed) { break; }
                }
            }
        }
    });

    stop.store(true, Ordering::Relaxed);
    let _ = rt_thread.join();
    let summary = pub_thread.join().unwrap_or_default();
    let _ = lc_thread.join();
    node.stop_spinner();
    drop(spin_task);
    Ok(summary)
}

/// Handles `cmd_vel` and `cmd_amplitude`: checks, counts and warns, then updates the target
/// (`cmd_vel` through the analysis worker, which may still reject an unreachable speed).
struct Commands {
    control: Arc<Mutex<Control>>,
    rejections: Arc<Rejections>,
}

impl Commands {
    fn speed(&self, v: f64) {
        let limits = lock(&self.control).config.limits;
        match check_speed(v, limits) {
            Ok(v) => lock(&self.control).request_speed(v),
            Err(e) => self.rejections.reject("cmd_vel", &e.to_string()),
        }
    }

    fn amplitude(&self, delta: f64) {
        let result = {
            let mut c = lock(&self.control);
            let model = c.config.model;
            check_amplitude(delta, &model).map(|p| c.command_amplitude(p))
        };
        if let Err(e) = result {
            self.rejections.reject("cmd_amplitude", &e.to_string());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn environment_is_read_like_rcl() {
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            DdsEnv::from_vars(move |k| {
                pairs
                    .iter()
                    .find(|(n, _)| *n == k)
                    .map(|(_, v)| v.to_string())
            })
        };
        let e = env(&[]).ok();
        assert_eq!(
            e,
            Some(DdsEnv {
                domain_id: 0,
                localhost_only: false
            })
        );
        let e = env(&[("ROS_DOMAIN_ID", "42"), ("ROS_LOCALHOST_ONLY", "1")]).ok();
        assert_eq!(
            e,
            Some(DdsEnv {
                domain_id: 42,
                localhost_only: true
            })
        );
        let e = env(&[("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")]).ok();
        assert!(e.is_some_and(|e| e.localhost_only));
        assert!(env(&[("ROS_DOMAIN_ID", "300")]).is_err());
        assert!(env(&[("ROS_DOMAIN_ID", "x")]).is_err());
    }

    #[test]
    fn names_resolve_against_the_namespace() {
        assert_eq!(resolve("/", "leg_force"), "/leg_force");
        assert_eq!(resolve("/robot", "leg_force"), "/robot/leg_force");
        assert_eq!(resolve("/robot", "/diagnostics"), "/diagnostics");
    }
}
