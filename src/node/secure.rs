//! SROS2 start-up as rcl does it (`rcl/src/rcl/security.c`): `ROS_SECURITY_ENABLE=true` turns
//! security on; `ROS_SECURITY_STRATEGY=Enforce` makes a missing or invalid enclave fatal, any
//! other value (or none) is `Permissive`: run unsecured with a warning. The enclave is
//! `ROS_SECURITY_ENCLAVE_OVERRIDE` if set, else `--ros-args --enclave NAME`, else the node's
//! fully qualified name (issue 18's choice: rcl since Foxy defaults to the root enclave `/`,
//! Dashing and Eloquent used the node's name; `--enclave /` gives rcl's); it resolves to
//! `$ROS_SECURITY_KEYSTORE/enclaves/<enclave>`.
//!
//! Before RustDDS sees the enclave, [`crate::security::check`] checks it against what this node
//! publishes and subscribes itself ([`own_topics`]), so a fault is reported with its file and
//! reason (exit status 2 under Enforce) instead of RustDDS's vague plugin error or a silent
//! failure to match.

use std::path::PathBuf;

use super::startup::Startup;
use super::{DdsEnv, NodeError};
use crate::params::fully_qualified_name;
use crate::telemetry::topics::{self, Direction};

/// What the `ROS_SECURITY_*` variables say.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SecurityEnv {
    /// `ROS_SECURITY_ENABLE` is exactly `true` (rcl compares case-sensitively).
    pub enable: bool,
    /// `ROS_SECURITY_STRATEGY` is exactly `Enforce`.
    pub enforce: bool,
    /// `ROS_SECURITY_KEYSTORE`.
    pub keystore: Option<PathBuf>,
    /// `ROS_SECURITY_ENCLAVE_OVERRIDE`.
    pub enclave_override: Option<String>,
}

impl SecurityEnv {
    /// Reads the process environment.
    pub fn from_env() -> Self {
        Self::from_vars(|k| std::env::var(k).ok())
    }

    /// Reads the variables through `get` (testable).
    pub fn from_vars(get: impl Fn(&str) -> Option<String>) -> Self {
        let nonempty = |k: &str| get(k).filter(|v| !v.is_empty());
        Self {
            enable: get("ROS_SECURITY_ENABLE").as_deref() == Some("true"),
            enforce: get("ROS_SECURITY_STRATEGY").as_deref() == Some("Enforce"),
            keystore: nonempty("ROS_SECURITY_KEYSTORE").map(PathBuf::from),
            enclave_override: nonempty("ROS_SECURITY_ENCLAVE_OVERRIDE"),
        }
    }
}

/// The enclave name in force: the override, else `--enclave`, else the node's FQN.
pub fn enclave_name(env: &SecurityEnv, startup: &Startup) -> String {
    env.enclave_override
        .clone()
        .or_else(|| startup.enclave_arg().map(str::to_string))
        .unwrap_or_else(|| fully_qualified_name(&startup.namespace, &startup.node_name))
}

/// How the node's participant is secured.
#[derive(Debug, Clone, PartialEq)]
pub enum Security {
    /// `ROS_SECURITY_ENABLE` is not `true`: as before.
    Off,
    /// Secured with the enclave `name` at `dir`.
    On {
        /// Enclave name.
        name: String,
        /// `<keystore>/enclaves/<name>`.
        dir: PathBuf,
        /// Subject of its certificate.
        subject: String,
    },
    /// Permissive and the enclave is unusable: unsecured, with this warning.
    Unsecured(String),
}

impl Security {
    /// The line the node logs at start-up (on `/rosout` and stderr).
    pub fn describe(&self) -> Option<String> {
        match self {
            Security::Off => None,
            Security::On { name, dir, subject } => Some(format!(
                "security: enclave {name} in force ({}, {subject}); DDS Security on",
                dir.display()
            )),
            Security::Unsecured(w) => Some(w.clone()),
        }
    }
}

/// The node's own DDS topics as (publish, name): what its permissions must grant. From the
/// topic table, ros2-client's own entities (`ros_discovery_info`, `rt/rosout`,
/// `rt/parameter_events`, the parameter services) and, for a managed node, the lifecycle
/// services and `~/transition_event`. Services: a server subscribes `rq<svc>Request` and
/// publishes `rr<svc>Reply` (the ROS 2 DDS naming, as SROS2's templates write it).
pub fn own_topics(startup: &Startup) -> Vec<(bool, String)> {
    let fqn = fully_qualified_name(&startup.namespace, &startup.node_name);
    let mut out: Vec<(bool, String)> = Vec::new();
    let resolve = |name: &str| {
        let full = if name.starts_with('/') {
            name.to_string()
        } else {
            format!("{}/{}", startup.namespace.trim_end_matches('/'), name)
        };
        format!("rt{}", startup.remap(&full))
    };
    for row in topics::table() {
        out.push((row.direction == Direction::Publish, resolve(row.name)));
    }
    out.push((true, "ros_discovery_info".into()));
    out.push((false, "ros_discovery_info".into()));
    out.push((true, "rt/rosout".into()));
    out.push((true, "rt/parameter_events".into()));
    let mut services: Vec<&str> = vec![
        "get_parameters",
        "get_parameter_types",
        "set_parameters",
        "set_parameters_atomically",
        "list_parameters",
        "describe_parameters",
    ];
    if startup.config.lifecycle {
        services.extend([
            "change_state",
            "get_state",
            "get_available_states",
            "get_available_transitions",
            "get_transition_graph",
        ]);
        out.push((true, format!("rt{fqn}/transition_event")));
    }
    for s in services {
        out.push((false, format!("rq{fqn}/{s}Request")));
        out.push((true, format!("rr{fqn}/{s}Reply")));
    }
    out
}

/// Decides the node's security from the environment, checking the enclave.
pub fn resolve(startup: &Startup, dds: &DdsEnv, env: &SecurityEnv) -> Result<Security, NodeError> {
    if !env.enable {
        return Ok(Security::Off);
    }
    let name = enclave_name(env, startup);
    let fail = |why: String| -> Result<Security, NodeError> {
        if env.enforce {
            Err(NodeError::Security(format!(
                "ROS_SECURITY_STRATEGY=Enforce, not starting: {why}"
            )))
        } else {
            Ok(Security::Unsecured(format!(
                "security: running UNSECURED (ROS_SECURITY_STRATEGY is Permissive): {why}"
            )))
        }
    };
    resolve_enclave(startup, dds, env, name).or_else(fail)
}

#[cfg(feature = "security")]
fn resolve_enclave(
    startup: &Startup,
    dds: &DdsEnv,
    env: &SecurityEnv,
    name: String,
) -> Result<Security, String> {
    use crate::security::check::{Needs, check_enclave};
    use crate::security::keystore::enclave_dir;
    use crate::security::permissions::Action;
    let keystore = env
        .keystore
        .as_ref()
        .ok_or("ROS_SECURITY_ENABLE=true but ROS_SECURITY_KEYSTORE is not set")?;
    let dir = enclave_dir(keystore, &name)?;
    let needs = Needs {
        domain_id: dds.domain_id,
        topics: own_topics(startup)
            .into_iter()
            .map(|(p, t)| {
                (
                    if p {
                        Action::Publish
                    } else {
                        Action::Subscribe
                    },
                    t,
                )
            })
            .collect(),
    };
    let info = check_enclave(&dir, &needs, chrono::Utc::now())
        .map_err(|f| format!("enclave {name}: {f}"))?;
    Ok(Security::On {
        name,
        dir,
        subject: info.subject,
    })
}

#[cfg(not(feature = "security"))]
fn resolve_enclave(
    _: &Startup,
    _: &DdsEnv,
    _: &SecurityEnv,
    name: String,
) -> Result<Security, String> {
    Err(format!(
        "ROS_SECURITY_ENABLE=true (enclave {name}) but this build has no `security` feature"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env(pairs: &[(&str, &str)]) -> SecurityEnv {
        SecurityEnv::from_vars(|k| {
            pairs
                .iter()
                .find(|(n, _)| *n == k)
                .map(|(_, v)| v.to_string())
        })
    }

    #[test]
    fn variables_are_read_as_rcl_reads_them() {
        assert!(!env(&[]).enable);
        assert!(!env(&[("ROS_SECURITY_ENABLE", "TRUE")]).enable);
        assert!(env(&[("ROS_SECURITY_ENABLE", "true")]).enable);
        assert!(env(&[("ROS_SECURITY_STRATEGY", "Enforce")]).enforce);
        assert!(!env(&[("ROS_SECURITY_STRATEGY", "Permissive")]).enforce);
        assert!(!env(&[]).enforce, "rcl's default is Permissive");
    }

    #[test]
    fn the_enclave_is_override_then_argument_then_node_name() {
        let argv = |a: &str| a.split_whitespace().map(String::from).collect::<Vec<_>>();
        let s = super::super::startup::startup(&argv("--ros-args -r __ns:=/robot")).unwrap();
        assert_eq!(enclave_name(&env(&[]), &s), "/robot/quartic_gait_node");
        let s = super::super::startup::startup(&argv("--ros-args --enclave /gait")).unwrap();
        assert_eq!(enclave_name(&env(&[]), &s), "/gait");
        let e = env(&[("ROS_SECURITY_ENCLAVE_OVERRIDE", "/over")]);
        assert_eq!(enclave_name(&e, &s), "/over");
    }

    #[test]
    fn off_without_enable_and_permissive_falls_back() {
        let s = Startup::defaults();
        let d = DdsEnv {
            domain_id: 0,
            localhost_only: true,
        };
        assert_eq!(resolve(&s, &d, &env(&[])).ok(), Some(Security::Off));
        let r = resolve(&s, &d, &env(&[("ROS_SECURITY_ENABLE", "true")]));
        assert!(matches!(r, Ok(Security::Unsecured(_))), "{r:?}");
        let r = resolve(
            &s,
            &d,
            &env(&[
                ("ROS_SECURITY_ENABLE", "true"),
                ("ROS_SECURITY_STRATEGY", "Enforce"),
            ]),
        );
        assert!(r.is_err_and(|e| e.exit_code() == 2));
    }

    #[test]
    fn own_topics_cover_the_table_and_services() {
        let t = own_topics(&Startup::defaults());
        for (p, n) in [
            (true, "rt/leg_force"),
            (true, "rt/gait_state"),
            (true, "rt/diagnostics"),
            (false, "rt/cmd_vel"),
            (false, "rt/clock"),
            (false, "rq/quartic_gait_node/set_parametersRequest"),
            (true, "rr/quartic_gait_node/set_parametersReply"),
            (true, "ros_discovery_info"),
            (true, "rt/rosout"),
        ] {
            assert!(t.contains(&(p, n.to_string())), "{n}: {t:?}");
        }
    }
}
