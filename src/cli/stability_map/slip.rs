//! `stability-map slip`: the spring-mass model over stiffness × angle of attack, steps from
//! y0 = ℓ0 (Geyer et al. Fig. 5).

use super::MapOutput;
use super::output::{
    axis_text, check_outputs, open_csv, runs, runs_text, sample_rows, with_progress,
};
use crate::analysis::stability_map::{Axis, SlipSweep};
use crate::plot::heatmap::{HeatMap, HeatPanel};
use clap::Args;
use serde_json::{Value, json};
use std::io::Write;

/// Arguments of `stability-map slip`.
// The field docs are the `--help` text, printed as written: units stay in brackets there.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Args, Debug)]
pub struct SlipMapArgs {
    /// Stiffness grid START:STOP:COUNT [N/m].
    #[arg(long, value_name = "START:STOP:COUNT")]
    pub k: Axis,
    /// Angle-of-attack grid START:STOP:COUNT [deg].
    #[arg(long, value_name = "START:STOP:COUNT")]
    pub angle: Axis,
    /// Forward speed ẋ0 at the first apex y0 = ℓ0 [m/s].
    #[arg(long, default_value_t = 5.0)]
    pub speed: f64,
    /// Mass m [kg].
    #[arg(long, default_value_t = 80.0)]
    pub mass: f64,
    /// Leg rest length ℓ0 [m].
    #[arg(long = "leg-length", default_value_t = 1.0)]
    pub leg_length: f64,
    /// Gravity g [m/s²].
    #[arg(long, default_value_t = 9.81)]
    pub gravity: f64,
    /// Use the approximate apex map (eq. 26) instead of integrating the stance.
    #[arg(long)]
    pub approx: bool,
    /// Steps per cell (Fig. 5: stable = more than 24, so 25).
    #[arg(long = "max-steps", default_value_t = 25)]
    pub max_steps: usize,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub output: MapOutput,
}

/// Runs `stability-map slip`.
pub(super) fn run(a: SlipMapArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    check_outputs(&a.output)?;
    if a.max_steps == 0 {
        return Err("--max-steps must be at least 1".into());
    }
    // Validate the fixed parameters once, with a clear message (cells only record failures).
    crate::model::slip::SlipParams::with_degrees(
        a.mass,
        a.k.start,
        a.leg_length,
        a.angle.start,
        a.gravity,
    )?;
    crate::model::slip::SlipParams::with_degrees(
        a.mass,
        a.k.stop,
        a.leg_length,
        a.angle.stop,
        a.gravity,
    )?;
    if !(a.speed.is_finite() && a.speed > 0.0) {
        return Err(format!("--speed must be a finite number > 0 m/s, got {}", a.speed).into());
    }
    let sw = SlipSweep {
        mass: a.mass,
        leg_length: a.leg_length,
        gravity: a.gravity,
        speed: a.speed,
        max_steps: a.max_steps,
        approximate: a.approx,
    };
    let (map, secs) = with_progress(a.k, a.angle, a.output.quiet, |k, ang| sw.cell(k, ang));
    let method = if a.approx {
        "approximate map (eq. 26)"
    } else {
        "numerical map (DOP853)"
    };
    let stable = map.cells.iter().filter(|c| c.stable).count();
    if let Some(p) = &a.output.csv {
        let mut w = open_csv(p, out)?;
        writeln!(w, "stiffness,angle_deg,steps,stable,stopped_by")?;
        for (k, c) in map.cells.iter().enumerate() {
            let (i, j) = (k % map.x.count, k / map.x.count);
            let why = match (c.failure, c.error) {
                (Some(f), _) => format!("\"{f}\""),
                (None, Some(e)) => e.to_string(),
                (None, None) => String::new(),
            };
            writeln!(
                w,
                "{},{},{},{},{}",
                map.x.value(i),
                map.y.value(j),
                c.steps,
                c.stable,
                why
            )?;
        }
        w.flush()?;
    }
    if let Some(f) = &a.output.figure {
        let fig = HeatMap {
            title: format!(
                "SLIP stability map (Geyer et al. 2005, Fig. 5), {method}: y0 = ℓ0, ẋ0 = {} m/s, m = {} kg, ℓ0 = {} m, g = {} m/s²",
                a.speed, a.mass, a.leg_length, a.gravity
            ),
            panels: vec![HeatPanel {
                caption: format!(
                    "successful steps (stable: more than 24), of {}",
                    a.max_steps
                ),
                x_label: "leg stiffness k [N/m]".into(),
                y_label: "angle of attack α0 [deg]".into(),
                x: map.x,
                y: map.y,
                values: map
                    .cells
                    .iter()
                    .map(|c| c.error.is_none().then_some(c.steps as f64))
                    .collect(),
                scale: (0.0, a.max_steps as f64),
                scale_label: "steps survived".into(),
                missing: "invalid".into(),
            }],
        };
        crate::plot::save(&fig, f, a.output.width, a.output.height)?;
    }
    let threads = rayon::current_num_threads();
    let rows = sample_rows(map.y.count, 15);
    let row_runs = |j: usize| runs(&map.x, (0..map.x.count).map(|i| map.get(i, j).stable));
    if a.output.json {
        let cells: Vec<Value> = map
            .cells
            .iter()
            .enumerate()
            .map(|(k, c)| {
                json!({
                    "stiffness": map.x.value(k % map.x.count),
                    "angle_deg": map.y.value(k / map.x.count),
                    "steps": c.steps,
                    "stable": c.stable,
                    "stopped_by": c.failure,
                    "error": c.error,
                })
            })
            .collect();
        let v = json!({
            "map": "slip",
            "method": if a.approx { "approximate" } else { "numerical" },
            "stiffness": map.x,
            "angle_deg": map.y,
            "sweep": sw,
            "cells_total": map.cells.len(),
            "cells_stable": stable,
            "seconds": secs,
            "threads": threads,
            "cells": cells,
        });
        writeln!(out, "{}", serde_json::to_string(&v)?)?;
        return Ok(());
    }
    writeln!(
        out,
        "SLIP stability map (Geyer et al. 2005, Fig. 5), {method}: y0 = ℓ0, ẋ0 = {} m/s, m = {} kg, ℓ0 = {} m, {} steps per cell",
        a.speed, a.mass, a.leg_length, a.max_steps
    )?;
    writeln!(out, "  grid: {}", axis_text("k", "N/m", &map.x))?;
    writeln!(out, "        {}", axis_text("α0", "deg", &map.y))?;
    writeln!(
        out,
        "  {} cells in {secs:.2} s on {threads} threads; stable (more than 24 steps): {stable} ({:.1} %)",
        map.cells.len(),
        100.0 * stable as f64 / map.cells.len() as f64
    )?;
    writeln!(
        out,
        "  {:>10}  {:>7}  stable k ranges [N/m]",
        "α0 [deg]", "stable"
    )?;
    for j in rows {
        let n = (0..map.x.count).filter(|&i| map.get(i, j).stable).count();
        writeln!(
            out,
            "  {:>10.3}  {:>7}  {}",
            map.y.value(j),
            n,
            runs_text(&row_runs(j), 0)
        )?;
    }
    Ok(())
}
