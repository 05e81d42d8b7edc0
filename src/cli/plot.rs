//! `quartic_gait plot KIND`: the papers' figures as PNG or SVG.

use super::ParamArgs;
use crate::plot::{self, Kind};
use clap::Args;
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `plot`.
// The field docs are the `--help` text, printed as written: units stay in brackets there.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Args, Debug)]
pub struct PlotArgs {
    /// Which figure: oscillator, accelerated, hop, apex-convergence, force, slip-return-map.
    #[arg(value_parser = parse_kind)]
    pub kind: Kind,
    /// Output file, .png or .svg (default: KIND.png).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Width [px].
    #[arg(long, default_value_t = 1600)]
    pub width: u32,
    /// Height [px].
    #[arg(long, default_value_t = 900)]
    pub height: u32,
    /// Gait for `force` (default: marathon) and `apex-convergence` (default: Table I).
    #[command(flatten)]
    #[allow(missing_docs)]
    pub params: ParamArgs,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

fn parse_kind(s: &str) -> Result<Kind, String> {
    s.parse()
}

/// Runs `plot`.
pub fn run(a: PlotArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    let path = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.png", a.kind.name())));
    let format = plot::Format::of(&path)?;
    let custom = !(a.params.params_file.is_empty() && a.params.param.is_empty());
    let gait = if custom {
        if !matches!(a.kind, Kind::Force | Kind::ApexConvergence) {
            return Err(format!(
                "--params-file / -p apply to the kinds force and apex-convergence only, not {}",
                a.kind.name()
            )
            .into());
        }
        Some(a.params.running_params()?)
    } else {
        None
    };
    let fig = a.kind.build(gait)?;
    plot::save(&fig, &path, a.width, a.height)?;
    let fmt = match format {
        plot::Format::Png => "png",
        plot::Format::Svg => "svg",
    };
    if a.json {
        let v = json!({
            "kind": a.kind.name(),
            "file": path.display().to_string(),
            "format": fmt,
            "width": a.width,
            "height": a.height,
            "title": fig.title,
            "description": a.kind.description(),
        });
        writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
    } else {
        writeln!(
            out,
            "wrote {} ({}, {} × {} px): {}",
            path.display(),
            fmt.to_uppercase(),
            a.width,
            a.height,
            a.kind.description()
        )?;
        writeln!(out, "  title: {}", fig.title)?;
    }
    Ok(())
}
