//! `quartic_gait steering-map`: the steering map of the 3-D template — the steady turning gaits
//! at each speed from φ = 0 to the largest stable turn, their yaw rate, heading change per
//! stride, leg force and friction requirement — as a table or JSON, and a figure.

use super::param_args::ParamArgs;
use crate::analysis::spatial::{FRICTION_COEFFICIENT, SteeringCurve, steering_curve};
use crate::plot::{self, Format};
use clap::Args;
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `steering-map`.
// The field docs are the `--help` text, printed as written: units stay in brackets there.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Args, Debug)]
pub struct SteeringMapArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub params: ParamArgs,
    /// Speeds of the map [m/s], comma-separated (δ is regulated to each).
    #[arg(long, value_delimiter = ',', default_values_t = [4.5, 5.0, 5.46, 6.0])]
    pub speeds: Vec<f64>,
    /// Turning gaits per speed, evenly spaced in φ from 0 to the limit (≥ 2).
    #[arg(long, default_value_t = 9)]
    pub points: usize,
    /// Friction coefficient μ_f of the friction cone on the leg force.
    #[arg(long, default_value_t = FRICTION_COEFFICIENT)]
    pub friction: f64,
    /// Draw the map, .png or .svg.
    #[arg(long)]
    pub figure: Option<PathBuf>,
    /// Figure width [px].
    #[arg(long, default_value_t = 1600)]
    pub width: u32,
    /// Figure height [px].
    #[arg(long, default_value_t = 700)]
    pub height: u32,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `steering-map`.
pub(crate) fn run(
    a: SteeringMapArgs,
    out: &mut dyn Write,
) -> Result<(), Box<dyn std::error::Error>> {
    if let Some(f) = &a.figure {
        plot::check_output(f)?;
        plot::check_size(a.width, a.height)?;
    }
    if a.speeds.is_empty() {
        return Err("--speeds: give at least one speed".into());
    }
    let p = a.params.running_params()?;
    let curves = a
        .speeds
        .iter()
        .map(|&v| steering_curve(&p, v, a.points, a.friction))
        .collect::<Result<Vec<SteeringCurve>, _>>()?;
    let figure = match &a.figure {
        Some(f) => {
            plot::save(
                &plot::steering::steering_map(&curves, a.friction),
                f,
                a.width,
                a.height,
            )?;
            let format = match plot::check_output(f)? {
                Format::Png => "png",
                Format::Svg => "svg",
            };
            Some(json!({
                "file": f.display().to_string(),
                "format": format,
                "width": a.width,
                "height": a.height,
            }))
        }
        None => None,
    };
    if a.json {
        let mut obj = json!({
            "friction": a.friction,
            "params": p,
            "curves": curves,
        });
        if let Some(f) = figure {
            obj["figure"] = f;
        }
        writeln!(out, "{}", serde_json::to_string_pretty(&obj)?)?;
        return Ok(());
    }
    writeln!(
        out,
        "Steering map of the 3-D template (friction cone μ_f = {}); φ: steering offset, + = left",
        a.friction
    )?;
    for c in &curves {
        let l = &c.limit.gait;
        writeln!(
            out,
            "{} m/s: limit φ = {:.4} rad ({:?}): ψ̇ = {:.4} rad/s, radius {:.2} m, a_lat = {:.3} m/s², peak force {:.1} N, friction {:.3}, multipliers {:.4} {:.4}",
            c.speed,
            l.steering,
            c.limit.reason,
            l.yaw_rate,
            l.radius,
            l.lateral_acceleration,
            l.peak_force,
            l.friction_required,
            l.multipliers[0],
            l.multipliers[1]
        )?;
        writeln!(
            out,
            "  {:>8} {:>10} {:>9} {:>8} {:>9} {:>8} {:>9}",
            "φ [rad]", "Δψ [rad]", "ψ̇ [rad/s]", "T [s]", "δ [m]", "h [m]", "f_max [N]"
        )?;
        for g in &c.gaits {
            writeln!(
                out,
                "  {:>8.4} {:>10.5} {:>9.4} {:>8.4} {:>9.5} {:>8.4} {:>9.1}",
                g.steering,
                g.heading_change,
                g.yaw_rate,
                g.period,
                g.amplitude,
                g.apex_height,
                g.peak_force
            )?;
        }
    }
    if let Some(path) = &a.figure {
        writeln!(
            out,
            "wrote {} ({} × {} px)",
            path.display(),
            a.width,
            a.height
        )?;
    }
    Ok(())
}
