//! The command line. Until the `params` module lands, only the embedded defaults are used and
//! `--ros-args` is refused.

use super::config::NodeConfig;
use super::{NODE_NAME, NodeError};

/// The node's identity and configuration after the command line.
pub struct Startup {
    /// Base name of the node.
    pub node_name: String,
    /// Namespace.
    pub namespace: String,
    /// Validated configuration.
    pub config: NodeConfig,
    /// Lowest level logged (rcl's numbers: 10 DEBUG … 50 FATAL).
    pub log_level: u8,
}

impl Startup {
    /// Start-up on the embedded defaults.
    pub fn defaults() -> Self {
        Self {
            node_name: NODE_NAME.into(),
            namespace: "/".into(),
            config: NodeConfig::default(),
            log_level: 20,
        }
    }

    /// Applies topic remaps (none yet).
    pub fn remap(&self, full_name: &str) -> String {
        full_name.to_string()
    }
}

/// Parses the command line.
pub fn startup(argv: &[String]) -> Result<Startup, NodeError> {
    if let Some(a) = argv.first() {
        return Err(NodeError::Config(format!(
            "argument {a:?} not supported yet (the params module is not merged)"
        )));
    }
    Ok(Startup::defaults())
}
