//! The command line of `perturb`.

use crate::params::ParameterValue;
use clap::{Args, ValueEnum};
use std::path::PathBuf;

/// When a push is applied (`--phase`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PhaseArg {
    /// At the apex of the stride after stride K.
    Apex,
    /// At its touchdown.
    Touchdown,
    /// At its maximum compression.
    MidStance,
    /// At its liftoff.
    Liftoff,
}

/// Arguments of `perturb`.
// The field docs are the `--help` text, printed as written: units stay in brackets there.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Args, Debug)]
pub struct PerturbArgs {
    /// ROS 2 parameter file of the unperturbed gait; may repeat.
    #[arg(long = "params-file", value_name = "FILE")]
    pub params_file: Vec<PathBuf>,
    /// Override a parameter of the unperturbed gait, `name:=value`; may repeat.
    #[arg(long = "base", value_name = "NAME:=VALUE", value_parser = crate::cli::param_args::parse_param_override)]
    pub base: Vec<(String, ParameterValue)>,
    /// Ground step down [cm] at the next touchdown after stride K.
    #[arg(long = "step-down", value_name = "CM", allow_hyphen_values = true)]
    pub step_down: Option<f64>,
    /// Ground step up [cm] at the next touchdown after stride K.
    #[arg(long = "step-up", value_name = "CM", allow_hyphen_values = true)]
    pub step_up: Option<f64>,
    /// Horizontal push [N·s] (forward > 0) in the stride after stride K.
    #[arg(long = "push-x", value_name = "NS", allow_hyphen_values = true)]
    pub push_x: Option<f64>,
    /// Vertical push [N·s] (up > 0) in the stride after stride K.
    #[arg(long = "push-y", value_name = "NS", allow_hyphen_values = true)]
    pub push_y: Option<f64>,
    /// When the push is applied.
    #[arg(long, value_enum, default_value = "apex")]
    pub phase: PhaseArg,
    /// Parameter step `name:=value` at the apex of stride K; may repeat.
    #[arg(short = 'p', value_name = "NAME:=VALUE", value_parser = crate::cli::param_args::parse_param_override)]
    pub param: Vec<(String, ParameterValue)>,
    /// Sweep step heights: the largest step down and up survived, open loop and controlled.
    #[arg(long = "sweep-steps")]
    pub sweep_steps: bool,
    /// Largest step of the sweep [cm].
    #[arg(long = "sweep-max", value_name = "CM", default_value_t = 30.0)]
    pub sweep_max: f64,
    /// Grid increment of the sweep [cm].
    #[arg(long = "sweep-increment", value_name = "CM", default_value_t = 1.0)]
    pub sweep_increment: f64,
    /// Bisection resolution of the sweep [cm].
    #[arg(long = "sweep-resolution", value_name = "CM", default_value_t = 0.01)]
    pub sweep_resolution: f64,
    /// Unperturbed strides K before the perturbation.
    #[arg(long = "at-stride", value_name = "K", default_value_t = 3, value_parser = count, allow_hyphen_values = true)]
    pub at_stride: usize,
    /// Strides simulated after the perturbation.
    #[arg(long = "max-strides", default_value_t = 300, value_parser = count, allow_hyphen_values = true)]
    pub max_strides: usize,
    /// Recovery tolerance on |ẋ − ẋ*| [m/s] and |h − h*| [m].
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    pub tol: f64,
    /// Run the stride-to-stride speed controller (δ set at every apex, §V-B).
    #[arg(long)]
    pub controller: bool,
    /// Write a figure, .png or .svg: apex ẋ and h vs stride, or (with --sweep-steps) strides
    /// to recover vs step height.
    #[arg(long, value_name = "FILE")]
    pub figure: Option<PathBuf>,
    /// Figure width [px].
    #[arg(long, default_value_t = 1600)]
    pub width: u32,
    /// Figure height [px].
    #[arg(long, default_value_t = 900)]
    pub height: u32,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// A stride count for clap (`--at-stride`, `--max-strides`).
fn count(s: &str) -> Result<usize, String> {
    s.trim()
        .parse::<usize>()
        .map_err(|_| format!("expected a whole number of strides ≥ 0, got `{s}`"))
}
