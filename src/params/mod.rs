//! Parameter files in the ROS 2 form and `name:=value` overrides.
//!
//! Pure code, no ROS dependency: the CLI and the node share it.
//! - [`parse_params_file`]/[`load_params_file`]: `--params-file` YAML with rcl's semantics
//!   (node-name blocks with `/**`, `/**/node`, `/ns/*` wildcards, nested maps flattened to
//!   `a.b`, rcl's scalar typing, homogeneous arrays), errors as `file:line:col: message`.
//! - [`parse_override`]: `-p name:=value`.
//! - [`parse_ros_args`]: the `--ros-args ... --` sections of a command line.
//! - [`ParameterSet::from_sources`]: defaults < files < `-p` overrides.

mod args;
mod file;
mod set;
mod value;
mod yaml;

pub use args::{
    LogLevel, NodeParam, OverrideError, Remap, RosArgs, RosArgsError, apply_remap,
    fully_qualified_name, parse_override, parse_ros_args, validate_namespace, validate_node_name,
};
pub use file::{
    FileLocation, PARAMS_KEY, ParamFileError, load_params_file, node_name_matches,
    parse_params_file,
};
pub use set::ParameterSet;
pub use value::{Origin, Parameter, ParameterValue};
