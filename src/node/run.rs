//! Start-up and the main thread: the DDS participant and node, the topics, the loop, the
//! publishing and worker threads, then the command streams until SIGINT or SIGTERM.

use std::net::Ipv4Addr;
use std::os::fd::OwnedFd;
use std::pin::pin;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, mpsc};
use std::time::Duration;

use futures::{FutureExt, StreamExt};
use ros2_client::dds::rustdds::DomainParticipantBuilder;
use ros2_client::ros2::LogLevel;
use ros2_client::{Context, ContextOptions, NodeName, NodeOptions};

use super::control::{Commands, Control, Job};
use super::dds::{PublishLoop, Publishers, TopicFactory};
use super::log::{Logger, Rejections, WarnLimiter};
use super::measured::MeasuredInput;
use super::startup::{Startup, startup};
use super::{DdsEnv, NodeError, dds_error, lock, worker};
use crate::rt::{
    Capacities, ResetPoint, RtOptions, RtThread, SimClock, SteadyClock, Target, rt_pair,
};
use crate::telemetry::topics;
use crate::telemetry::{Drain, IoCounters, StampOrigin, Summary, Timebase};

/// Runs the node with the process arguments (after the program name) until SIGINT/SIGTERM.
pub fn run(argv: &[String]) -> Result<Summary, NodeError> {
    let startup = startup(argv)?;
    let env = DdsEnv::from_env()?;
    run_with(startup, env)
}

fn context(env: DdsEnv) -> Result<Context, NodeError> {
    if env.localhost_only {
        let dp = DomainParticipantBuilder::new(env.domain_id)
            .with_only_networks([Ipv4Addr::LOCALHOST])
            .build()
            .map_err(dds_error("participant"))?;
        Context::from_domain_participant(dp).map_err(dds_error("context"))
    } else {
        Context::with_options(ContextOptions::new().domain_id(env.domain_id))
            .map_err(dds_error("context"))
    }
}

/// Runs the node with a parsed start-up and DDS environment.
pub fn run_with(startup: Startup, env: DdsEnv) -> Result<Summary, NodeError> {
    let config = startup.config.clone();
    let start = ResetPoint::limit_cycle(config.model)
        .map_err(|e| NodeError::NoLimitCycle(e.to_string()))?;
    let ctx = context(env)?;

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
    // The loop starts on the start-up target, with the configured feedback.
    lock(&control).send_target();

    // Parameters: declared with the start-up values; the same validation for every set.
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
            lock(&c_val).config.with_runnable(name, value).map(|_| ())
        }))
        .parameter_set_action(Box::new(move |name, value| {
            let mut c = lock(&c_set);
            let new = c.config.with_runnable(name, value)?;
            c.apply(new);
            Ok(())
        }));
    let node_name = NodeName::new(&startup.namespace, &startup.node_name)
        .map_err(|e| NodeError::Config(format!("node name: {e:?}")))?;
    let mut node = ctx
        .new_node(node_name, options)
        .map_err(dds_error("node"))?;
    let min_level = startup.log_level;
    let log = Logger::new(&node, min_level);

    let mut factory = TopicFactory {
        node: &mut node,
        startup: &startup,
    };
    let pubs = Publishers::create(&mut factory)?;
    let cmd_vel = factory.subscription(&topics::CMD_VEL)?;
    let cmd_amplitude = factory.subscription(&topics::CMD_AMPLITUDE)?;
    let clock_sub = factory.subscription(&topics::CLOCK)?;
    let odom_sub = factory.subscription(&topics::MEASURED_ODOM)?;

    let stop = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(sig, stop.clone())?;
    }
    let spinner = node.spinner().map_err(dds_error("spinner"))?;
    let spin_task = smol::spawn(spinner.spin());

    // The loop thread and its clock; it signals the publishing thread through an eventfd.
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
        (Some(feed.clone()), StampOrigin::Sim(feed), t, w)
    } else {
        // Stamps: the system time when the loop's steady clock starts, plus k / rate_hz.
        let clock = SteadyClock::start();
        let origin = crate::rt::clock::system_time_ns();
        let (t, w) = RtThread::spawn(core, clock, rt_opts, Some(wake_tx))?;
        (None, StampOrigin::Fixed(origin), t, w)
    };
    for w in &warnings {
        log.log(LogLevel::Warn, w);
    }

    let counters = Arc::new(IoCounters::default());
    let mut measured = MeasuredInput {
        queue: io.measured,
        origin: origin.clone(),
        control: control.clone(),
        counters: counters.clone(),
        warnings: WarnLimiter::new(Logger::new(&node, min_level)),
        last_t: None,
    };
    let rejections = Arc::new(Rejections::new(
        counters.clone(),
        Logger::new(&node, min_level),
    ));
    let drain = Drain::new(
        io.samples,
        io.events,
        io.stats,
        counters.clone(),
        Timebase::Live(origin),
        config.rate_hz,
        node.fully_qualified_name(),
    );
    let publisher = PublishLoop::new(
        pubs,
        drain,
        counters,
        Logger::new(&node, min_level),
        control.clone(),
        wake_rx,
        stop.clone(),
    );
    let pub_thread = std::thread::Builder::new()
        .name("qg-pub".into())
        .spawn(move || publisher.run())?;
    let lc_thread = worker::spawn(
        job_rx,
        control.clone(),
        rejections.clone(),
        Logger::new(&node, min_level),
        stop.clone(),
    )?;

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
        let mut odom = pin!(odom_sub.async_stream());
        let mut ticker = smol::Timer::interval(Duration::from_millis(100));
        loop {
            futures::select! {
                m = vel.select_next_some() => {
                    if let Ok((m, _)) = m { commands.speed(m.linear.x); }
                }
                m = amp.select_next_some() => {
                    if let Ok((m, _)) = m { commands.amplitude(m.data); }
                }
                m = odom.select_next_some() => {
                    if let Ok((m, _)) = m { measured.take(&m); }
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
