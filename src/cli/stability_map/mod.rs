//! `quartic_gait stability-map`: two-parameter sweeps in parallel, with a progress bar, a
//! summary table (or JSON), CSV and a heat-map figure. One file per map kind; the quartic
//! maps share their report (`quartic`), all maps their output helpers (`output`).

use clap::{Args, Subcommand};
use std::io::Write;
use std::path::PathBuf;

mod eps_delta;
mod gait;
mod output;
mod quartic;
mod slip;

pub use eps_delta::EpsDeltaArgs;
pub use gait::GaitMapArgs;
pub use quartic::DisturbArgs;
pub use slip::SlipMapArgs;

/// Arguments of `stability-map`.
#[derive(Args, Debug)]
pub struct StabilityMapArgs {
    /// Which two parameters to sweep.
    #[command(subcommand)]
    pub command: MapCommand,
}

/// The sweeps.
#[derive(Subcommand, Debug)]
pub enum MapCommand {
    /// Spring-mass model: stiffness k × angle of attack α0, steps from y0 = ℓ0 (Geyer Fig. 5).
    Slip(SlipMapArgs),
    /// Quartic model: energy regulation ε × amplitude δ around a gait.
    EpsDelta(EpsDeltaArgs),
    /// Quartic model designed by §V-A: speed × contact time.
    Gait(GaitMapArgs),
}

/// Output options shared by the sweeps.
// The field docs are the `--help` text, printed as written: units stay in brackets there.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Args, Debug, Clone)]
pub struct MapOutput {
    /// Write every cell as CSV (`-`: standard output).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write a heat map, .png or .svg.
    #[arg(long)]
    pub figure: Option<PathBuf>,
    /// Figure width [px].
    #[arg(long, default_value_t = 1600)]
    pub width: u32,
    /// Figure height [px].
    #[arg(long, default_value_t = 800)]
    pub height: u32,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
    /// Print one JSON object (summary and every cell).
    #[arg(long)]
    pub json: bool,
}

/// Runs `stability-map`.
pub fn run(a: StabilityMapArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    match a.command {
        MapCommand::Slip(a) => slip::run(a, out),
        MapCommand::EpsDelta(a) => eps_delta::run(a, out),
        MapCommand::Gait(a) => gait::run(a, out),
    }
}
