//! Parameter files in the ROS 2 form and `name:=value` overrides.
//!
//! Pure code, no ROS dependency: the CLI and the node share it.
//! - [`parse_params_file`]/[`load_params_file`]: `--params-file` YAML with rcl's semantics
//!   (node-name blocks with `/**`, `/**/node`, `/ns/*` wildcards, nested maps flattened to
//!   `a.b`, rcl's scalar typing, homogeneous arrays), errors as `file:line:col: message`.
//! - [`parse_override`]: `-p name:=value`.
//! - [`parse_ros_args`]: the `--ros-args ... --` sections of a command line, with the `-r`
//!   remapping rules resolved by [`apply_remap`].
//! - [`ParameterSet::from_sources`]: defaults < files < `-p` overrides.
//!
//! The files, each importing only those listed before it: `value` (values and their origin),
//! `scalar` (rcl's typing of one scalar), `yaml` (the YAML tree), `yaml_value` (YAML nodes as
//! values), `names` (rmw's and rcl's name rules), `overrides`, `remap`, `ros_args`,
//! `file_error`, `node_blocks` (node-name blocks and their matching), `file`, `set`.

mod file;
mod file_error;
pub(crate) mod names;
mod node_blocks;
mod overrides;
mod remap;
mod ros_args;
mod scalar;
mod set;
mod value;
mod yaml;
mod yaml_value;

pub use file::{
    ParamsFile, load_params_file, open_params_file, parse_params_file, read_params_file,
};
pub use file_error::{FileLocation, ParamFileError};
pub use names::{fully_qualified_name, validate_namespace, validate_node_name};
pub use node_blocks::{PARAMS_KEY, node_name_matches};
pub use overrides::{OverrideError, parse_override};
pub use remap::Remap;
pub use ros_args::{LogLevel, NodeParam, RosArgs, RosArgsError, apply_remap, parse_ros_args};
pub use set::{ParameterSet, UnmatchedFile};
pub use value::{Origin, Parameter, ParameterValue};
