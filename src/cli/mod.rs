//! The `quartic_gait` command-line tool: design a gait, find its limit cycle, simulate it.
//! All printing and file output of the library's tools lives here, one file per subcommand;
//! this module holds the command line itself and the dispatch.

use clap::{Parser, Subcommand};
use std::io::Write;

pub mod bag;
mod cycle_report;
mod design;
mod hopper;
mod limit_cycle;
mod param_args;
pub mod perturb;
pub mod plot;
#[cfg(feature = "security")]
pub mod security;
mod simulate;
pub mod slip;
mod speed_regulate;
pub mod stability_map;
mod steering_map;

pub use design::DesignArgs;
pub use hopper::HopperArgs;
pub use limit_cycle::LimitCycleArgs;
pub use param_args::ParamArgs;
pub use simulate::SimulateArgs;
pub use speed_regulate::SpeedRegulateArgs;
pub use steering_map::SteeringMapArgs;

/// Command-line interface of `quartic_gait`.
#[derive(Parser, Debug)]
#[command(
    name = "quartic_gait",
    version,
    about = "Design, analyse and simulate the quartic running model"
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Parameterize the running model from gait numbers (§V-A, eqs. 16–23).
    Design(DesignArgs),
    /// Find the limit cycle (fixed point of the apex map) and its gait metrics.
    LimitCycle(LimitCycleArgs),
    /// Simulate strides and write the time series and events as CSV.
    Simulate(SimulateArgs),
    /// Find the amplitude δ whose limit cycle runs at a target speed (§V-B).
    SpeedRegulate(SpeedRegulateArgs),
    /// The spring-mass (SLIP) baseline of Geyer, Seyfarth & Blickhan (2005).
    Slip(slip::SlipArgs),
    /// Periodic orbit and Floquet multipliers of the Zelei–Insperger two-mass hopper.
    Hopper(hopper::HopperArgs),
    /// Draw a figure of the papers (PNG or SVG).
    Plot(plot::PlotArgs),
    /// Sweep two parameters: stability per cell, as a table, CSV and a heat map.
    StabilityMap(stability_map::StabilityMapArgs),
    /// Perturbation experiments: ground steps, pushes, parameter steps; strides to recover.
    Perturb(perturb::PerturbArgs),
    /// The 3-D template's steering map: steady turns vs steering offset and speed, and the limit.
    SteeringMap(SteeringMapArgs),
    /// SROS2 keystores without ROS: create-keystore, create-enclave, create-permission.
    #[cfg(feature = "security")]
    Security(security::SecurityArgs),
}

/// Runs the subcommand of `cli`, writing its output to `out`.
pub fn run(cli: Cli, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    match cli.command {
        Command::Design(a) => design::run(a, out),
        Command::LimitCycle(a) => limit_cycle::run(a, out),
        Command::Simulate(a) => simulate::run(a, out),
        Command::SpeedRegulate(a) => speed_regulate::run(a, out),
        Command::Slip(a) => slip::run(a, out),
        Command::Hopper(a) => hopper::run(a, out),
        Command::Plot(a) => plot::run(a, out),
        Command::StabilityMap(a) => stability_map::run(a, out),
        Command::Perturb(a) => perturb::run(a, out),
        Command::SteeringMap(a) => steering_map::run(a, out),
        #[cfg(feature = "security")]
        Command::Security(a) => security::run(a, out),
    }
}
