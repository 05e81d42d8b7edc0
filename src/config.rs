//! Model configuration from parameter sets: the running-model parameters read from the
//! layered parameter sources (embedded default < `--params-file` < `-p`), checked by name, type
//! and physical range.

use crate::model::ModelError;
use crate::model::running::{PARAMETER_NAMES, RunningParams};
use crate::params::{Origin, ParamFileError, Parameter, ParameterSet, parse_params_file};
use std::path::{Path, PathBuf};

/// The embedded default parameter file (the marathon gait of Table II, ε = 5).
pub const DEFAULT_PARAMS_YAML: &str = include_str!("../params/marathon.yaml");
/// The node name the parameter files address.
pub const NODE_NAME: &str = "quartic_gait_node";

/// Configuration errors: where the bad value came from and why it is bad.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// A parameter file could not be read or parsed.
    #[error(transparent)]
    File(#[from] ParamFileError),
    /// A parameter that the model does not know.
    #[error("unknown parameter `{name}` ({origin}); known parameters: {known}")]
    Unknown {
        /// Its name.
        name: String,
        /// Where it was set.
        origin: Origin,
        /// The known names.
        known: String,
    },
    /// A parameter of the wrong type.
    #[error("parameter `{name}` ({origin}) must be a {expected}, got {got}")]
    WrongType {
        /// Its name.
        name: String,
        /// Where it was set.
        origin: Origin,
        /// Expected type.
        expected: &'static str,
        /// The value given.
        got: String,
    },
    /// A value out of its physical range.
    #[error("{error} (set at {origin})")]
    Invalid {
        /// The model's complaint.
        error: ModelError,
        /// Where the offending value was set.
        origin: Origin,
    },
}

/// The embedded defaults as parameters.
pub fn default_parameters() -> Result<Vec<Parameter>, ParamFileError> {
    let mut ps = parse_params_file(
        DEFAULT_PARAMS_YAML,
        Path::new("params/marathon.yaml (embedded)"),
        &format!("/{NODE_NAME}"),
    )?;
    for p in &mut ps {
        p.origin = Origin::Default;
    }
    Ok(ps)
}

/// Layers the embedded defaults, the files and the overrides for the node `node_fqn`.
pub fn layered(
    files: &[PathBuf],
    overrides: &[(String, crate::params::ParameterValue)],
    node_fqn: &str,
) -> Result<ParameterSet, ConfigError> {
    Ok(ParameterSet::from_sources(
        default_parameters()?,
        files,
        overrides,
        node_fqn,
    )?)
}

/// Reads a double parameter (integers accepted, as users write `stiffness: 9824`).
pub fn get_f64(set: &ParameterSet, name: &str) -> Result<Option<(f64, Origin)>, ConfigError> {
    let Some(p) = set.get(name) else {
        return Ok(None);
    };
    match p.value.as_f64() {
        Some(v) => Ok(Some((v, p.origin.clone()))),
        None => Err(ConfigError::WrongType {
            name: name.to_string(),
            origin: p.origin.clone(),
            expected: "double",
            got: p.value.to_string(),
        }),
    }
}

/// The running-model parameters of a set; every name must be one of `known` (the model's
/// [`PARAMETER_NAMES`] plus those of the caller, e.g. the node's `rate_hz`).
pub fn running_params(
    set: &ParameterSet,
    extra_known: &[&str],
) -> Result<RunningParams, ConfigError> {
    let known: Vec<&str> = PARAMETER_NAMES.iter().chain(extra_known).copied().collect();
    if let Some(p) = set.unknown(&known).first() {
        return Err(ConfigError::Unknown {
            name: p.name.clone(),
            origin: p.origin.clone(),
            known: known.join(", "),
        });
    }
    let mut v = [0.0; 7];
    let mut origins: Vec<Origin> = Vec::with_capacity(7);
    let defaults = RunningParams::marathon();
    let fallback = [
        defaults.mass,
        defaults.leg_length,
        defaults.stiffness,
        defaults.energy_regulation,
        defaults.amplitude,
        defaults.vbla_mu,
        defaults.gravity,
    ];
    for (i, name) in PARAMETER_NAMES.iter().enumerate() {
        let (value, origin) = get_f64(set, name)?.unwrap_or((fallback[i], Origin::Default));
        v[i] = value;
        origins.push(origin);
    }
    RunningParams::new(v[0], v[1], v[2], v[3], v[4], v[5], v[6]).map_err(|error| {
        let origin = match error {
            ModelError::InvalidParameter { name, .. } => PARAMETER_NAMES
                .iter()
                .position(|n| *n == name)
                .map(|i| origins[i].clone())
                .unwrap_or(Origin::Default),
            ModelError::InvalidState(_) => Origin::Default,
        };
        ConfigError::Invalid { error, origin }
    })
}
