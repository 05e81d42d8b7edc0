//! The standard ROS 2 command line (`--ros-args -p … --params-file … -r … --log-level …`),
//! parsed by [`crate::params`], resolved into the node's start-up configuration.

use crate::params::{self, ParameterSet, RosArgs};

use super::parameters::{NodeConfig, declared_names};
use super::{NODE_NAME, NodeError};

/// The node's identity and configuration after the command line.
pub struct Startup {
    /// Base name of the node (after `-r __node:=…`).
    pub node_name: String,
    /// Namespace (after `-r __ns:=…`).
    pub namespace: String,
    /// Validated configuration (defaults < params files < `-p`).
    pub config: NodeConfig,
    /// Lowest level logged (rcl's numbers: 10 DEBUG … 50 FATAL).
    pub log_level: u8,
    /// Warnings to log once the node exists (a parameter file with no block for the node).
    pub warnings: Vec<String>,
    args: RosArgs,
}

impl Startup {
    /// Start-up on the embedded defaults, without a command line.
    pub fn defaults() -> Self {
        Self {
            node_name: NODE_NAME.into(),
            namespace: "/".into(),
            config: NodeConfig::default(),
            log_level: 20,
            warnings: Vec::new(),
            args: RosArgs::default(),
        }
    }

    /// `--ros-args --enclave NAME` (`-e`), if given.
    pub fn enclave_arg(&self) -> Option<&str> {
        self.args.enclave.as_deref()
    }

    /// Applies the `-r from:=to` topic remaps to a fully qualified name.
    pub fn remap(&self, full_name: &str) -> String {
        params::apply_remap(&self.args, NODE_NAME, full_name)
    }
}

/// Converts a parsed value to ros2-client's type.
pub(crate) fn to_ros(v: &params::ParameterValue) -> ros2_client::ParameterValue {
    use params::ParameterValue as P;
    use ros2_client::ParameterValue as R;
    match v {
        P::Bool(b) => R::Boolean(*b),
        P::Integer(i) => R::Integer(*i),
        P::Double(x) => R::Double(*x),
        P::String(s) => R::String(s.clone()),
        P::BoolArray(a) => R::BooleanArray(a.clone()),
        P::IntegerArray(a) => R::IntegerArray(a.clone()),
        P::DoubleArray(a) => R::DoubleArray(a.clone()),
        P::StringArray(a) => R::StringArray(a.clone()),
    }
}

fn log_level_number(l: params::LogLevel) -> u8 {
    use params::LogLevel as L;
    match l {
        L::Debug => 10,
        L::Info => 20,
        L::Warn => 30,
        L::Error => 40,
        L::Fatal => 50,
    }
}

/// Parses the command line (program name excluded) into a validated start-up: an unknown
/// parameter, a malformed file (named with file:line) or an invalid value is an error.
pub fn startup(argv: &[String]) -> Result<Startup, NodeError> {
    let args = params::parse_ros_args(argv).map_err(|e| NodeError::Config(e.to_string()))?;
    if let Some(extra) = args.user_args.first() {
        return Err(NodeError::Config(format!(
            "unexpected argument {extra:?} (options go after --ros-args)"
        )));
    }
    let node_name = args.resolved_node_name(NODE_NAME).to_string();
    let namespace = {
        let ns = args.resolved_namespace(NODE_NAME);
        if ns.starts_with('/') {
            ns.to_string()
        } else {
            format!("/{ns}")
        }
    };
    let fqn = params::fully_qualified_name(&namespace, &node_name);
    let set =
        ParameterSet::from_sources([], &args.params_files, &args.params_for(&node_name), &fqn)
            .map_err(|e| NodeError::Config(e.to_string()))?;
    let known: Vec<&str> = declared_names().collect();
    if let Some(p) = set.unknown(&known).first() {
        return Err(NodeError::Config(format!(
            "unknown parameter `{}` ({}); declared: {}",
            p.name,
            p.origin,
            known.join(", ")
        )));
    }
    let config = NodeConfig::default()
        .with_start_up(
            set.iter()
                .map(|p| (p.name.clone(), to_ros(&p.value), &p.origin)),
        )
        .map_err(NodeError::Config)?;
    let log_level = args.log_level.map(log_level_number).unwrap_or(20);
    let warnings = set
        .unmatched_files()
        .iter()
        .map(|u| u.to_string())
        .collect();
    Ok(Startup {
        node_name,
        namespace,
        config,
        log_level,
        warnings,
        args,
    })
}
