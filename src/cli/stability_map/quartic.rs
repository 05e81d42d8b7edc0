//! What the two quartic sweeps share: the disturbed start of each cell and the report of a
//! map (CSV, heat map, JSON, summary table).

use super::MapOutput;
use super::output::{axis_text, open_csv, runs, runs_text, sample_rows};
use crate::analysis::stability_map::{Disturbance, Map, QuarticCell};
use crate::plot::heatmap::{HeatMap, HeatPanel};
use clap::Args;
use serde_json::{Value, json};
use std::io::Write;

/// The disturbed start of the quartic sweeps.
// The field docs are the `--help` text, printed as written: units stay in brackets there.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Args, Debug, Clone)]
pub struct DisturbArgs {
    /// Strides to run from the disturbed start.
    #[arg(long, default_value_t = 50)]
    pub strides: usize,
    /// Relative apex-speed disturbance at the start.
    #[arg(
        long = "disturb-speed",
        default_value_t = 0.05,
        allow_hyphen_values = true
    )]
    pub disturb_speed: f64,
    /// Apex-height disturbance at the start [m].
    #[arg(
        long = "disturb-height",
        default_value_t = 0.02,
        allow_hyphen_values = true
    )]
    pub disturb_height: f64,
}

impl DisturbArgs {
    /// The disturbance, checked.
    pub(super) fn get(&self) -> Result<Disturbance, String> {
        if self.strides == 0 {
            return Err("--strides must be at least 1".into());
        }
        if !(self.disturb_speed.is_finite() && self.disturb_speed > -1.0) {
            return Err(format!(
                "--disturb-speed must be a finite relative change > −1, got {}",
                self.disturb_speed
            ));
        }
        if !self.disturb_height.is_finite() {
            return Err("--disturb-height must be finite".into());
        }
        Ok(Disturbance {
            speed: self.disturb_speed,
            height: self.disturb_height,
            strides: self.strides,
        })
    }
}

/// Names and units of a quartic sweep.
pub(super) struct QuarticLabels {
    pub(super) title: String,
    pub(super) x: (&'static str, &'static str, &'static str),
    pub(super) y: (&'static str, &'static str, &'static str),
}

/// Writes the CSV, the figure and the JSON or the summary table of a quartic map, as `o` asks.
pub(super) fn quartic_report(
    map: &Map<QuarticCell>,
    secs: f64,
    labels: &QuarticLabels,
    d: &Disturbance,
    o: &MapOutput,
    out: &mut dyn Write,
) -> Result<(), Box<dyn std::error::Error>> {
    let ((xn, xu, xc), (yn, yu, yc)) = (labels.x, labels.y);
    let stable = |c: &QuarticCell| c.stable(d.strides);
    if let Some(p) = &o.csv {
        let mut w = open_csv(p, out)?;
        writeln!(
            w,
            "{xc},{yc},valid,fixed_point,apex_speed,apex_height,max_multiplier,strides,final_error,stable"
        )?;
        let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
        for (k, c) in map.cells.iter().enumerate() {
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{},{}",
                map.x.value(k % map.x.count),
                map.y.value(k / map.x.count),
                c.valid,
                c.fixed_point,
                opt(c.apex.map(|a| a[0])),
                opt(c.apex.map(|a| a[1])),
                opt(c.max_multiplier),
                c.strides,
                opt(c.final_error),
                stable(c)
            )?;
        }
        w.flush()?;
    }
    if let Some(f) = &o.figure {
        let x_label = format!("{xn} [{xu}]");
        let y_label = format!("{yn} [{yu}]");
        let fig = HeatMap {
            title: labels.title.clone(),
            panels: vec![
                HeatPanel {
                    caption: "|λ|max of the apex map".into(),
                    x_label: x_label.clone(),
                    y_label: y_label.clone(),
                    x: map.x,
                    y: map.y,
                    values: map.cells.iter().map(|c| c.max_multiplier).collect(),
                    scale: (0.0, 1.2),
                    scale_label: "|λ|max (clamped at 1.2)".into(),
                    missing: "no fixed point".into(),
                },
                HeatPanel {
                    caption: format!(
                        "strides survived, start ẋ {:+} %, h {:+} m",
                        d.speed * 100.0,
                        d.height
                    ),
                    x_label,
                    y_label,
                    x: map.x,
                    y: map.y,
                    values: map
                        .cells
                        .iter()
                        .map(|c| c.valid.then_some(c.strides as f64))
                        .collect(),
                    scale: (0.0, d.strides as f64),
                    scale_label: "strides".into(),
                    missing: "invalid".into(),
                },
            ],
        };
        crate::plot::save(&fig, f, o.width, o.height)?;
    }
    let n = map.cells.len();
    let with_fp = map.cells.iter().filter(|c| c.fixed_point).count();
    let n_stable = map.cells.iter().filter(|c| stable(c)).count();
    let invalid = map.cells.iter().filter(|c| !c.valid).count();
    let threads = rayon::current_num_threads();
    if o.json {
        let cells: Vec<Value> = map
            .cells
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let mut v = json!({
                    xc: map.x.value(k % map.x.count),
                    yc: map.y.value(k / map.x.count),
                    "stable": stable(c),
                });
                if let (Value::Object(m), Ok(Value::Object(c))) = (&mut v, serde_json::to_value(c))
                {
                    m.extend(c);
                }
                v
            })
            .collect();
        let v = json!({
            "map": labels.title,
            xc: map.x,
            yc: map.y,
            "disturbance": d,
            "cells_total": n,
            "cells_invalid": invalid,
            "cells_with_fixed_point": with_fp,
            "cells_stable": n_stable,
            "seconds": secs,
            "threads": threads,
            "cells": cells,
        });
        writeln!(out, "{}", serde_json::to_string(&v)?)?;
        return Ok(());
    }
    writeln!(out, "{}", labels.title)?;
    writeln!(out, "  grid: {}", axis_text(xn, xu, &map.x))?;
    writeln!(out, "        {}", axis_text(yn, yu, &map.y))?;
    writeln!(
        out,
        "  start: fixed point with ẋ·(1 {:+}), h {:+} m; {} strides per cell",
        d.speed, d.height, d.strides
    )?;
    writeln!(
        out,
        "  {n} cells in {secs:.2} s on {threads} threads: {invalid} invalid, {with_fp} with a fixed point, {n_stable} stable (|λ|max < 1 and all strides survived)"
    )?;
    writeln!(
        out,
        "  {:>12}  {:>6}  {:>6}  {:>9}  stable {xn} ranges [{xu}]",
        format!("{yn} [{yu}]"),
        "f.p.",
        "stable",
        "min|λ|max"
    )?;
    for j in sample_rows(map.y.count, 15) {
        let row: Vec<&QuarticCell> = (0..map.x.count).map(|i| map.get(i, j)).collect();
        let fp = row.iter().filter(|c| c.fixed_point).count();
        let st = row.iter().filter(|c| stable(c)).count();
        let min_l = row
            .iter()
            .filter_map(|c| c.max_multiplier)
            .fold(f64::INFINITY, f64::min);
        let r = runs(&map.x, row.iter().map(|c| stable(c)));
        writeln!(
            out,
            "  {:>12.4}  {:>6}  {:>6}  {:>9}  {}",
            map.y.value(j),
            fp,
            st,
            if min_l.is_finite() {
                format!("{min_l:.4}")
            } else {
                "—".into()
            },
            runs_text(&r, 3)
        )?;
    }
    Ok(())
}
