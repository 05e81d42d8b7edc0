//! The parameter sources shared by the subcommands: `--params-file` and `-p name:=value`.

use crate::config::{self, ConfigError};
use crate::model::running::RunningParams;
use crate::params::{ParameterValue, parse_override};
use clap::Args;
use std::path::PathBuf;

/// Parameter sources shared by the subcommands.
#[derive(Args, Debug, Clone, Default)]
pub struct ParamArgs {
    /// ROS 2 parameter file (`quartic_gait_node: ros__parameters: …`); may repeat.
    #[arg(long = "params-file", value_name = "FILE")]
    pub params_file: Vec<PathBuf>,
    /// Override a parameter, `name:=value`; may repeat.
    #[arg(short = 'p', value_name = "NAME:=VALUE", value_parser = parse_param_override)]
    pub param: Vec<(String, ParameterValue)>,
}

/// `-p name:=value` for clap: the override, or why it was rejected.
pub(crate) fn parse_param_override(s: &str) -> Result<(String, ParameterValue), String> {
    parse_override(s).map_err(|e| e.to_string())
}

impl ParamArgs {
    /// The validated model parameters.
    pub fn running_params(&self) -> Result<RunningParams, ConfigError> {
        let set = config::layered(
            &self.params_file,
            &self.param,
            &format!("/{}", config::NODE_NAME),
        )?;
        // The tool reads the node's parameter files: one addressed to another node applies
        // nothing, as it would not to the node.
        for u in set.unmatched_files() {
            eprintln!("quartic_gait: warning: {u}");
        }
        config::running_params(&set, &[])
    }
}
