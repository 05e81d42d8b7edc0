//! `quartic_gait stability-map`: two-parameter sweeps in parallel, with a progress bar, a
//! summary table (or JSON), CSV and a heat-map figure.

use super::ParamArgs;
use crate::analysis::fixed_point;
use crate::analysis::stability_map::{
    Axis, Disturbance, Map, QuarticCell, SlipSweep, quartic_cell, sweep,
};
use crate::model::parameterization::GaitSpec;
use crate::model::running::RunningParams;
use crate::plot::heatmap::{HeatMap, HeatPanel};
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde_json::{Value, json};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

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

/// Arguments of `stability-map slip`.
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

/// The disturbed start of the quartic sweeps.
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
    fn get(&self) -> Result<Disturbance, String> {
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

/// Arguments of `stability-map eps-delta`.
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

/// Arguments of `stability-map gait`.
#[derive(Args, Debug)]
pub struct GaitMapArgs {
    /// Speed grid START:STOP:COUNT [m/s].
    #[arg(long, value_name = "START:STOP:COUNT")]
    pub speed: Axis,
    /// Contact-time grid START:STOP:COUNT [s].
    #[arg(long = "contact-time", value_name = "START:STOP:COUNT")]
    pub contact_time: Axis,
    /// Mass m [kg].
    #[arg(long, default_value_t = 55.17)]
    pub mass: f64,
    /// Leg rest length ℓ0 [m].
    #[arg(long = "leg-length", default_value_t = 1.0)]
    pub leg_length: f64,
    /// Duty factor DF.
    #[arg(long = "duty-factor", default_value_t = 0.25)]
    pub duty_factor: f64,
    /// Energy regulation ε [1/m²].
    #[arg(long = "energy-regulation", default_value_t = 5.0)]
    pub energy_regulation: f64,
    /// Gravity g [m/s²].
    #[arg(long, default_value_t = 9.81)]
    pub gravity: f64,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub disturb: DisturbArgs,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub output: MapOutput,
}

/// Runs `stability-map`.
pub fn run(a: StabilityMapArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    match a.command {
        MapCommand::Slip(a) => slip(a, out),
        MapCommand::EpsDelta(a) => eps_delta(a, out),
        MapCommand::Gait(a) => gait(a, out),
    }
}

fn check_outputs(o: &MapOutput) -> Result<(), Box<dyn std::error::Error>> {
    if let Some(f) = &o.figure {
        crate::plot::Format::of(f)?;
    }
    Ok(())
}

/// Runs `f` over the grid with a progress bar on stderr (hidden when quiet or not a TTY).
fn with_progress<C: Send>(
    x: Axis,
    y: Axis,
    quiet: bool,
    f: impl Fn(f64, f64) -> C + Sync,
) -> (Map<C>, f64) {
    let n = (x.count * y.count) as u64;
    let target = if quiet || !std::io::stderr().is_terminal() {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    };
    let bar = ProgressBar::with_draw_target(Some(n), target);
    if let Ok(style) = ProgressStyle::with_template(
        "{elapsed_precise} [{bar:40}] {pos}/{len} cells, {per_sec}, ETA {eta}",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    let t0 = Instant::now();
    let map = sweep(x, y, f, &|| bar.inc(1));
    let dt = t0.elapsed().as_secs_f64();
    bar.finish_and_clear();
    (map, dt)
}

fn open_csv<'a>(path: &Path, out: &'a mut dyn Write) -> Result<Box<dyn Write + 'a>, String> {
    if path.as_os_str() == "-" {
        Ok(Box::new(std::io::BufWriter::new(out)))
    } else {
        let f = std::fs::File::create(path)
            .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
        Ok(Box::new(std::io::BufWriter::new(f)))
    }
}

fn axis_text(name: &str, unit: &str, a: &Axis) -> String {
    format!(
        "{name} {}–{} {unit} ({} values, spacing {:.4})",
        a.start,
        a.stop,
        a.count,
        a.step()
    )
}

/// The contiguous runs of `true` in one row, as value ranges.
fn runs(axis: &Axis, flags: impl Iterator<Item = bool>) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    let mut last = 0;
    for (i, f) in flags.enumerate() {
        match (f, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push((axis.value(s), axis.value(i - 1)));
                start = None;
            }
            _ => {}
        }
        last = i;
    }
    if let Some(s) = start {
        out.push((axis.value(s), axis.value(last)));
    }
    out
}

fn runs_text(r: &[(f64, f64)], digits: usize) -> String {
    if r.is_empty() {
        return "—".into();
    }
    r.iter()
        .map(|(a, b)| format!("{a:.digits$}–{b:.digits$}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Up to `n` evenly spaced row indices.
fn sample_rows(count: usize, n: usize) -> Vec<usize> {
    if count <= n {
        return (0..count).collect();
    }
    let mut v: Vec<usize> = (0..n).map(|i| i * (count - 1) / (n - 1)).collect();
    v.dedup();
    v
}

fn slip(a: SlipMapArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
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

/// Names and units of a quartic sweep.
struct QuarticLabels {
    title: String,
    x: (&'static str, &'static str, &'static str),
    y: (&'static str, &'static str, &'static str),
}

fn quartic_report(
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

fn eps_delta(a: EpsDeltaArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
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

fn gait(a: GaitMapArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    check_outputs(&a.output)?;
    let d = a.disturb.get()?;
    let spec = |v: f64, tc: f64| GaitSpec {
        speed: v,
        mass: a.mass,
        leg_length: a.leg_length,
        contact_time: tc,
        duty_factor: a.duty_factor,
        gravity: a.gravity,
    };
    // The fixed inputs, with a clear message (cells only record an invalid design).
    for (name, v, ok) in [
        ("--mass", a.mass, a.mass > 0.0),
        ("--leg-length", a.leg_length, a.leg_length > 0.0),
        (
            "--duty-factor",
            a.duty_factor,
            a.duty_factor > 0.0 && a.duty_factor < 0.5,
        ),
        (
            "--energy-regulation",
            a.energy_regulation,
            a.energy_regulation > 0.0,
        ),
        ("--gravity", a.gravity, a.gravity > 0.0),
    ] {
        if !(v.is_finite() && ok) {
            return Err(format!("{name} = {v} is out of range").into());
        }
    }
    let eps = a.energy_regulation;
    let (map, secs) = with_progress(a.speed, a.contact_time, a.output.quiet, |v, tc| {
        let s = spec(v, tc);
        match s.design() {
            Ok(dz) => {
                let h = a.leg_length * dz.touchdown_angle_deg.to_radians().sin()
                    + dz.touchdown_vy * dz.touchdown_vy / (2.0 * a.gravity);
                quartic_cell(dz.running_params(&s, eps), Some([v, h]), &d)
            }
            Err(e) => quartic_cell(Err(e), None, &d),
        }
    });
    let labels = QuarticLabels {
        title: format!(
            "Quartic running model designed by §V-A, stability over speed × contact time: m = {} kg, ℓ0 = {} m, DF = {}, ε = {} 1/m²",
            a.mass, a.leg_length, a.duty_factor, eps
        ),
        x: ("speed v", "m/s", "speed"),
        y: ("contact time t_c", "s", "contact_time"),
    };
    quartic_report(&map, secs, &labels, &d, &a.output, out)
}
