//! Start-up and the main thread: the DDS participant and node, the topics, the engine, then the
//! command streams (and, for a managed node, the lifecycle services) until SIGINT or SIGTERM.

use std::net::Ipv4Addr;
use std::pin::pin;
use std::sync::atomic::{AtomicBool, AtomicI64, Ordering};
use std::sync::{Arc, Mutex, mpsc};
use std::time::Duration;

use futures::future::Either;
use futures::{FutureExt, StreamExt};
use ros2_client::dds::rustdds::DomainParticipantBuilder;
use ros2_client::ros2::LogLevel;
use ros2_client::{Context, NodeName, NodeOptions};

use super::control::{Commands, Control, Job};
use super::dds::{Publishers, TopicFactory};
use super::engine::{ConfigureError, Engine, Shared, TimeSource};
use super::lifecycle::{Callback, Machine, Outcome};
use super::lifecycle_server::{self as lcs, LifecycleServers};
use super::log::{Logger, Rejections};
use super::secure::{self, Security, SecurityEnv};
use super::service_layout::ServiceLayout;
use super::startup::{Startup, startup};
use super::{DdsEnv, NodeError, dds_error, lock};
use crate::ros::msg::lifecycle_msgs::ChangeStateResponse;
use crate::rt::handoff::latest_slot;
use crate::rt::{ResetPoint, SimClock, Target};
use crate::telemetry::topics;
use crate::telemetry::{IoCounters, Summary};

/// Runs the node with the process arguments (after the program name) until SIGINT/SIGTERM.
pub fn run(argv: &[String]) -> Result<Summary, NodeError> {
    let startup = startup(argv)?;
    let env = DdsEnv::from_env()?;
    run_with(startup, env)
}

/// The participant, secured by the enclave when [`Security::On`]. One builder for every case,
/// so the loopback-only restriction and the security plugins combine.
fn context(env: DdsEnv, security: &Security) -> Result<Context, NodeError> {
    #[cfg_attr(not(feature = "security"), allow(unused_mut))]
    let mut dpb = DomainParticipantBuilder::new(env.domain_id);
    if env.localhost_only {
        dpb = dpb.with_only_networks([Ipv4Addr::LOCALHOST]);
    }
    #[cfg(feature = "security")]
    if let Security::On { dir, .. } = security {
        use ros2_client::dds::rustdds::DomainParticipantSecurityConfigFiles;
        // SROS2 keys are unencrypted PKCS#8 (RustDDS reads no encrypted key): no password.
        dpb = dpb.builtin_security(
            DomainParticipantSecurityConfigFiles::with_ros_default_names(dir, String::new()),
        );
    }
    #[cfg(not(feature = "security"))]
    let _ = security;
    let dp = dpb.build().map_err(dds_error("participant"))?;
    Context::from_domain_participant(dp).map_err(dds_error("context"))
}

/// Runs the node with a parsed start-up and DDS environment.
pub fn run_with(startup: Startup, env: DdsEnv) -> Result<Summary, NodeError> {
    let config = startup.config.clone();
    // A plain node must run at once: parameters without a limit cycle stop it here (exit 2).
    // A managed node reports them when asked to configure.
    let start = ResetPoint::limit_cycle(config.model);
    if !config.lifecycle {
        start
            .as_ref()
            .map_err(|e| NodeError::NoLimitCycle(e.to_string()))?;
    }
    // Before any DDS entity: an Enforce failure exits here, with the file and the reason.
    let security = secure::resolve(&startup, &env, &SecurityEnv::from_env())?;
    // The DDS side's priority, set on this thread before the participant exists: the threads
    // started after it inherit it (RustDDS's event loop and discovery, the spinner's executor,
    // the publishing thread), and this thread takes the commands. The worker leaves it; the
    // loop sets its own, above it.
    let dds_priority = config.dds_realtime_priority;
    let dds_priority_refused = (dds_priority > 0)
        .then(|| crate::rt::set_current_fifo(dds_priority).err())
        .flatten();
    let ctx = context(env, &security)?;

    // The loop's command slots are connected at configure; until then they lead nowhere.
    let (job_tx, job_rx) = mpsc::channel::<Job>();
    let (targets, _) = latest_slot();
    let (resets, _) = latest_slot();
    let commanded = start.as_ref().map_or(0.0, |s| s.speed);
    let control = Arc::new(Mutex::new(Control {
        config: config.clone(),
        target: Target::fixed(config.model, commanded),
        speed_request: None,
        yaw_rate_request: 0.0,
        generation: 0,
        targets,
        resets,
        jobs: job_tx,
    }));

    // Services answer in the request layout of the client's RMW: rmw_cyclonedds_cpp puts the
    // request id in the payload, rmw_fastrtps_cpp (the default RMW) in the DDS sample info.
    let layout = ServiceLayout::from_env();
    // Parameters: declared with the start-up values; the same validation for every set.
    let mut options = NodeOptions::new()
        .enable_rosout(true)
        .start_parameter_services(true)
        .parameter_service_mapping(layout.mapping());
    for (name, value) in config.values() {
        options = options.declare_parameter(name, value);
    }
    // Every set request is judged as a whole (an atomic set of several parameters is one change
    // of the configuration) and only what the model can run is accepted; nothing is applied
    // otherwise, so `get_parameters` always reports what runs.
    let c_val = control.clone();
    let c_set = control.clone();
    options = options
        .parameter_batch_validator(Box::new(move |params| {
            lock(&c_val).config.with_all(params).map(|_| ())
        }))
        .parameter_batch_set_action(Box::new(move |params| {
            let mut c = lock(&c_set);
            let new = c.config.with_all(params)?;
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
    for w in &startup.warnings {
        log.log(LogLevel::Warn, w);
    }
    match dds_priority_refused {
        Some(e) => log.log(
            LogLevel::Warn,
            &format!("dds_realtime_priority: {e}; the DDS side runs with the default scheduler (needs CAP_SYS_NICE or an rtprio limit)"),
        ),
        None if dds_priority > 0 => log.log(
            LogLevel::Info,
            &format!("DDS side (RustDDS's threads, qg-pub, command intake) at SCHED_FIFO {dds_priority}, below the loop's {}", config.realtime_priority),
        ),
        None => {}
    }
    match &security {
        Security::Off => {}
        Security::On { .. } => log.log(LogLevel::Info, &security.describe().unwrap_or_default()),
        Security::Unsecured(w) => log.log(LogLevel::Warn, w),
    }
    log.log(LogLevel::Info, layout.describe());

    let mut factory = TopicFactory {
        node: &mut node,
        startup: &startup,
    };
    let pubs = Publishers::create(&mut factory)?;
    let cmd_vel = factory.subscription(&topics::CMD_VEL)?;
    let cmd_amplitude = factory.subscription(&topics::CMD_AMPLITUDE)?;
    let clock_sub = factory.subscription(&topics::CLOCK)?;
    let odom_sub = factory.subscription(&topics::MEASURED_ODOM)?;
    let fqn = node.fully_qualified_name();
    let servers = if config.lifecycle {
        Some(LifecycleServers::create(&mut node, &fqn, layout.mapping())?)
    } else {
        None
    };

    let stop = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(sig, stop.clone())?;
    }
    let spinner = node.spinner().map_err(dds_error("spinner"))?;
    let spin_task = smol::spawn(spinner.spin());

    let sim_feed = config.use_sim_time.then(|| SimClock::new().1);
    let time = match &sim_feed {
        Some(feed) => TimeSource::Sim(feed.clone()),
        None => TimeSource::Steady(Arc::new(AtomicI64::new(0))),
    };
    let counters = Arc::new(IoCounters::default());
    let rejections = Arc::new(Rejections::new(
        counters.clone(),
        Logger::new(&node, min_level),
        Logger::new(&node, min_level),
    ));
    let mut engine = Engine::new(
        Shared {
            control: control.clone(),
            counters,
            rejections: rejections.clone(),
            time,
            hardware_id: fqn,
            min_level,
        },
        pubs,
        job_rx,
    );
    let mut machine = Machine::default();
    if servers.is_none() {
        engine.configure(&node).map_err(|e| match e {
            ConfigureError::Refused(e) => NodeError::NoLimitCycle(e),
            ConfigureError::Fatal(e) => NodeError::Dds(e),
        })?;
        engine.activate(&log).map_err(NodeError::Dds)?;
    }

    let how = match &start {
        Ok(s) => format!(
            "limit cycle: apex speed {:.4} m/s, height {:.4} m",
            s.speed, s.height
        ),
        Err(e) => format!("no limit cycle yet ({e})"),
    };
    log.log(
        LogLevel::Info,
        &format!(
            "{} at {} Hz on domain {}{}; {how}",
            if servers.is_some() {
                "managed node, unconfigured,"
            } else {
                "running"
            },
            config.rate_hz,
            env.domain_id,
            if env.localhost_only {
                " (localhost only)"
            } else {
                ""
            },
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
        let (mut change, mut get_state, mut states, mut transitions, mut graph) = match &servers {
            Some(s) => (
                Either::Left(s.change_state.receive_request_stream()),
                Either::Left(s.get_state.receive_request_stream()),
                Either::Left(s.get_available_states.receive_request_stream()),
                Either::Left(s.get_available_transitions.receive_request_stream()),
                Either::Left(s.get_transition_graph.receive_request_stream()),
            ),
            None => (
                Either::Right(futures::stream::pending()),
                Either::Right(futures::stream::pending()),
                Either::Right(futures::stream::pending()),
                Either::Right(futures::stream::pending()),
                Either::Right(futures::stream::pending()),
            ),
        };
        let mut ticker = smol::Timer::interval(Duration::from_millis(100));
        loop {
            futures::select! {
                m = vel.select_next_some() => {
                    if let Ok((m, _)) = m { commands.twist(m.linear.x, m.linear.y, m.angular.z); }
                }
                m = amp.select_next_some() => {
                    if let Ok((m, _)) = m { commands.amplitude(m.data); }
                }
                m = odom.select_next_some() => {
                    if let Ok((m, _)) = m { engine.measured(&m); }
                }
                m = clk.select_next_some() => {
                    if let (Ok((m, _)), Some(feed)) = (m, &sim_feed) { feed.set(m.clock.as_nanos()); }
                }
                r = change.select_next_some() => {
                    if let (Ok((id, req)), Some(s)) = (r, &servers) {
                        let success = change_state(&mut machine, &mut engine, s, &node, &log,
                            req.transition.id, &req.transition.label);
                        let _ = s.change_state.async_send_response(id, ChangeStateResponse { success }).await;
                    }
                }
                r = get_state.select_next_some() => {
                    if let (Ok((id, _)), Some(s)) = (r, &servers) {
                        let _ = s.get_state.async_send_response(id, lcs::get_state(&machine)).await;
                    }
                }
                r = states.select_next_some() => {
                    if let (Ok((id, _)), Some(s)) = (r, &servers) {
                        let _ = s.get_available_states.async_send_response(id, lcs::get_available_states()).await;
                    }
                }
                r = transitions.select_next_some() => {
                    if let (Ok((id, _)), Some(s)) = (r, &servers) {
                        let _ = s.get_available_transitions
                            .async_send_response(id, lcs::get_available_transitions(&machine)).await;
                    }
                }
                r = graph.select_next_some() => {
                    if let (Ok((id, _)), Some(s)) = (r, &servers) {
                        let _ = s.get_transition_graph.async_send_response(id, lcs::get_transition_graph()).await;
                    }
                }
                _ = ticker.next().fuse() => {
                    if stop.load(Ordering::Relaxed) { break; }
                }
            }
        }
    });

    let _ = engine.cleanup();
    node.stop_spinner();
    drop(spin_task);
    Ok(engine.summary)
}

/// One `~/change_state` request: the transition, its callback on the engine, the completion,
/// both published on `~/transition_event`; returns whether it succeeded.
fn change_state(
    machine: &mut Machine,
    engine: &mut Engine,
    servers: &LifecycleServers,
    node: &ros2_client::Node,
    log: &Logger,
    id: u8,
    label: &str,
) -> bool {
    let Some((requested, callback)) = machine.begin(id, label) else {
        log.log(
            LogLevel::Warn,
            &format!(
                "lifecycle: transition {id} ({label:?}) is not available in state {}",
                machine.state().label()
            ),
        );
        return false;
    };
    servers.publish_transition(&requested);
    let result = match callback {
        Callback::Configure => engine.configure(node).map_err(|e| match e {
            ConfigureError::Refused(e) => (Outcome::Failure, e),
            ConfigureError::Fatal(e) => (Outcome::Error, e),
        }),
        Callback::Activate => engine.activate(log).map_err(|e| (Outcome::Error, e)),
        Callback::Deactivate => engine.deactivate().map_err(|e| (Outcome::Error, e)),
        Callback::Cleanup => engine.cleanup().map_err(|e| (Outcome::Error, e)),
        Callback::Shutdown(_) => {
            let _ = engine.cleanup();
            Ok(())
        }
    };
    let outcome = match &result {
        Ok(()) => Outcome::Success,
        Err((o, e)) => {
            log.log(
                LogLevel::Error,
                &format!("lifecycle: {} failed: {e}", requested.label),
            );
            *o
        }
    };
    let done = machine.finish(outcome);
    servers.publish_transition(&done);
    if done.goal == super::lifecycle::State::ErrorProcessing {
        let handled = if engine.is_configured() {
            engine.cleanup().is_ok()
        } else {
            true
        };
        let end = machine.finish(if handled {
            Outcome::Success
        } else {
            Outcome::Failure
        });
        servers.publish_transition(&end);
    }
    log.log(
        LogLevel::Info,
        &format!(
            "lifecycle: {} → {}",
            requested.label,
            machine.state().label()
        ),
    );
    outcome == Outcome::Success
}
