//! `stability-map eps-delta`: the quartic model over energy regulation ε × amplitude δ around
//! a gait.

use super::MapOutput;
use super::output::{check_outputs, with_progress};
use super::quartic::{DisturbArgs, QuarticLabels, quartic_report};
use crate::analysis::fixed_point;
use crate::analysis::stability_map::{Axis, quartic_cell};
use crate::cli::ParamArgs;
use crate::model::running::RunningParams;
use clap::Args;
use std::io::Write;

/// Arguments of `stability-map eps-delta`.
// The field docs are the `--help` text, printed as written: units stay in brackets there.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Args, Debug)]
pub struct EpsDeltaArgs {
    /// Energy-regulation grid START:STOP:COUNT [1/m²].
    #[arg(long, value_name = "START:STOP:COUNT")]
    pub eps: Axis,
    /// Amplitude grid START:STOP:COUNT [m].
    #[arg(long, value_name = "START:STOP:COUNT")]
    pub delta: Axis,
    /// The other parameters (default: the marathon gait).
    #[command(flatten)]
    #[allow(missing_docs)]
    pub params: ParamArgs,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub disturb: DisturbArgs,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub output: MapOutput,
}

/// Runs `stability-map eps-delta`.
pub(super) fn run(a: EpsDeltaArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    check_outputs(&a.output)?;
    let d = a.disturb.get()?;
    let base = a.params.running_params()?;
    let fallback = fixed_point(base, None)
        .ok()
        .map(|lc| [lc.fixed_point[1], lc.apex_height]);
    let (map, secs) = with_progress(a.eps, a.delta, a.output.quiet, |e, dl| {
        let p = RunningParams {
            energy_regulation: e,
            amplitude: dl,
            ..base
        }
        .validated();
        quartic_cell(p, fallback, &d)
    });
    let labels = QuarticLabels {
        title: format!(
            "Quartic running model, stability over ε × δ: m = {} kg, ℓ0 = {} m, k = {} N/m, μ = {}, g = {} m/s²",
            base.mass, base.leg_length, base.stiffness, base.vbla_mu, base.gravity
        ),
        x: ("ε", "1/m²", "energy_regulation"),
        y: ("δ", "m", "amplitude"),
    };
    quartic_report(&map, secs, &labels, &d, &a.output, out)
}
