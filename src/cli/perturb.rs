//! `perturb`: ground steps, pushes and parameter steps on the limit cycle; strides to recover
//! or the failure; `--sweep-steps` for the largest step down and up survived; `--figure`.

use super::ParamArgs;
use crate::analysis::perturb::{
    self, Experiment, Failure, Outcome, Perturbation, PushPhase, Report, StepLimit, StepSweep,
};
use crate::math::Vec2;
use crate::params::ParameterValue;
use crate::plot::perturb::{RecoveryFigure, SweepFigure, SweepMode};
use crate::plot::{self, Figure, Format};
use clap::{Args, ValueEnum};
use serde_json::{Value, json};
use std::io::Write;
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
#[derive(Args, Debug)]
pub struct PerturbArgs {
    /// ROS 2 parameter file of the unperturbed gait; may repeat.
    #[arg(long = "params-file", value_name = "FILE")]
    pub params_file: Vec<PathBuf>,
    /// Override a parameter of the unperturbed gait, `name:=value`; may repeat.
    #[arg(long = "base", value_name = "NAME:=VALUE", value_parser = super::parse_param_override)]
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
    #[arg(short = 'p', value_name = "NAME:=VALUE", value_parser = super::parse_param_override)]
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

fn count(s: &str) -> Result<usize, String> {
    s.trim()
        .parse::<usize>()
        .map_err(|_| format!("expected a whole number of strides ≥ 0, got `{s}`"))
}

type Res<T> = Result<T, Box<dyn std::error::Error>>;

fn positive_cm(name: &str, v: f64) -> Res<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v / 100.0)
    } else {
        Err(format!("{name} must be a finite height > 0 in cm, got {v}").into())
    }
}

fn phase(p: PhaseArg) -> PushPhase {
    match p {
        PhaseArg::Apex => PushPhase::Apex,
        PhaseArg::Touchdown => PushPhase::Touchdown,
        PhaseArg::MidStance => PushPhase::MidStance,
        PhaseArg::Liftoff => PushPhase::Liftoff,
    }
}

/// Runs `perturb`.
pub fn run(a: PerturbArgs, out: &mut dyn Write) -> Res<()> {
    let base_args = ParamArgs {
        params_file: a.params_file.clone(),
        param: a.base.clone(),
    };
    let params = base_args.running_params()?;
    if !(a.tol.is_finite() && a.tol > 0.0) {
        return Err(format!("--tol must be a finite number > 0, got {}", a.tol).into());
    }
    if a.max_strides == 0 {
        return Err("--max-strides must be at least 1".into());
    }
    if let Some(f) = &a.figure {
        plot::check_size(a.width, a.height)?;
        plot::check_output(f)?;
    }
    let push = a.push_x.is_some() || a.push_y.is_some();
    let kinds = [
        a.step_down.is_some(),
        a.step_up.is_some(),
        push,
        !a.param.is_empty(),
        a.sweep_steps,
    ];
    match kinds.iter().filter(|k| **k).count() {
        0 => {
            return Err("choose a perturbation: --step-down CM, --step-up CM, --push-x/--push-y N·s, -p name:=value, or --sweep-steps".into());
        }
        1 => {}
        _ => {
            return Err("choose one perturbation at a time (--step-down, --step-up, --push-x/--push-y, -p or --sweep-steps)".into());
        }
    }
    let mut e = Experiment {
        params,
        perturbation: Perturbation::GroundStep { height: 0.0 },
        at_stride: a.at_stride,
        max_strides: a.max_strides,
        tol: a.tol,
        controller: a.controller,
    };
    if a.sweep_steps {
        return sweep(&a, e, out);
    }
    // What was done (for the figure), and when (for the report).
    let (what, when) = if let Some(cm) = a.step_down {
        e.perturbation = Perturbation::GroundStep {
            height: -positive_cm("--step-down", cm)?,
        };
        (
            format!("step down {cm} cm"),
            format!("at the next touchdown after stride {}", a.at_stride),
        )
    } else if let Some(cm) = a.step_up {
        e.perturbation = Perturbation::GroundStep {
            height: positive_cm("--step-up", cm)?,
        };
        (
            format!("step up {cm} cm"),
            format!("at the next touchdown after stride {}", a.at_stride),
        )
    } else if push {
        let (px, py) = (a.push_x.unwrap_or(0.0), a.push_y.unwrap_or(0.0));
        if !(px.is_finite() && py.is_finite()) {
            return Err(format!(
                "--push-x and --push-y must be finite impulses in N·s, got {px}, {py}"
            )
            .into());
        }
        e.perturbation = Perturbation::Push {
            impulse: Vec2::new(px, py),
            phase: phase(a.phase),
        };
        let at = match a.phase {
            PhaseArg::Apex => "apex",
            PhaseArg::Touchdown => "touchdown",
            PhaseArg::MidStance => "mid-stance",
            PhaseArg::Liftoff => "liftoff",
        };
        (
            format!("push ({px}, {py}) N·s at the {at}"),
            format!("of the stride after stride {}", a.at_stride),
        )
    } else {
        let mut all = a.base.clone();
        all.extend(a.param.iter().cloned());
        let stepped = ParamArgs {
            params_file: a.params_file.clone(),
            param: all,
        }
        .running_params()?;
        e.perturbation = Perturbation::ParamStep { params: stepped };
        let names: Vec<String> = a.param.iter().map(|(n, v)| format!("{n} := {v}")).collect();
        (
            format!("parameter step {}", names.join(", ")),
            format!("at the apex of stride {}", a.at_stride),
        )
    };
    let description = format!("{what} {when}");
    let r = perturb::run(&e)?;
    let figure = match &a.figure {
        Some(f) => {
            let fig = RecoveryFigure::new(&r, &what, &params, a.tol);
            Some(save_figure(&fig, &fig.title, f, &a)?)
        }
        None => None,
    };
    if a.json {
        let mut v = report_json(&r);
        if let Value::Object(o) = &mut v {
            o.insert("perturbation".into(), json!(description));
            o.insert("controller".into(), json!(a.controller));
            o.insert("tol".into(), json!(a.tol));
            o.insert("at_stride".into(), json!(a.at_stride));
            if let Some(fig) = figure {
                o.insert("figure".into(), fig);
            }
        }
        writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
    } else {
        write_report(out, &description, &e, &r)?;
        write_figure(out, figure.as_ref())?;
    }
    Ok(())
}

/// Renders `fig` to `path` with the size options of `a`; the JSON description of the file.
fn save_figure(
    fig: &impl Figure,
    title: &str,
    path: &std::path::Path,
    a: &PerturbArgs,
) -> Res<Value> {
    plot::save(fig, path, a.width, a.height)?;
    let format = match plot::check_output(path)? {
        Format::Png => "png",
        Format::Svg => "svg",
    };
    Ok(json!({
        "file": path.display().to_string(),
        "format": format,
        "width": a.width,
        "height": a.height,
        "title": title,
    }))
}

/// The "wrote …" line after the table.
fn write_figure(out: &mut dyn Write, fig: Option<&Value>) -> Res<()> {
    if let Some(v) = fig {
        writeln!(
            out,
            "wrote {} ({}, {} × {} px)",
            v["file"].as_str().unwrap_or(""),
            v["format"].as_str().unwrap_or("").to_uppercase(),
            v["width"],
            v["height"]
        )?;
        writeln!(out, "  title: {}", v["title"].as_str().unwrap_or(""))?;
    }
    Ok(())
}

fn report_json(r: &Report) -> Value {
    let (strides, failure) = match &r.outcome {
        Outcome::Recovered { strides } => (json!(strides), Value::Null),
        Outcome::NotRecovered { .. } => (Value::Null, Value::Null),
        Outcome::Failed(f) => (Value::Null, failure_json(f)),
    };
    json!({
        "outcome": match r.outcome {
            Outcome::Recovered { .. } => "recovered",
            Outcome::NotRecovered { .. } => "not_recovered",
            Outcome::Failed(_) => "failed",
        },
        "strides_to_recover": strides,
        "failure": failure,
        "fixed_point": { "speed": r.start.0, "apex_height": r.start.1 },
        "target": r.target.map(|(v, h)| json!({ "speed": v, "apex_height": h })),
        "apexes": r.apexes,
    })
}

fn failure_json(f: &Failure) -> Value {
    json!({
        "stride": f.stride,
        "t": if f.t.is_finite() { json!(f.t) } else { Value::Null },
        "kind": f.kind,
        "message": f.message,
        "detail": f.detail,
    })
}

fn write_report(out: &mut dyn Write, what: &str, e: &Experiment, r: &Report) -> Res<()> {
    let mode = if e.controller {
        "with the speed controller"
    } else {
        "open loop"
    };
    writeln!(out, "Perturbation: {what} ({mode})")?;
    writeln!(
        out,
        "  gait: ẋ* = {:.5} m/s, h* = {:.5} m (fixed point of the apex map, §V)",
        r.start.0, r.start.1
    )?;
    if let Some((v, h)) = r.target
        && (v != r.start.0 || h != r.start.1)
    {
        writeln!(out, "  target after it: ẋ* = {v:.5} m/s, h* = {h:.5} m")?;
    }
    writeln!(
        out,
        "  {:>6}  {:>9}  {:>9}  {:>9}  {:>8}",
        "stride", "t [s]", "ẋ [m/s]", "h [m]", "|Δ|max"
    )?;
    let n = r.apexes.len();
    for (i, a) in r.apexes.iter().enumerate() {
        if n > 24 && i == 12 {
            writeln!(out, "  {:>6}", "…")?;
        }
        if n > 24 && (12..n - 12).contains(&i) {
            continue;
        }
        writeln!(
            out,
            "  {:>6}  {:>9.4}  {:>9.5}  {:>9.5}  {:>8.1e}",
            a.stride, a.t, a.speed, a.apex_height, a.deviation
        )?;
    }
    match &r.outcome {
        Outcome::Recovered { strides } => writeln!(
            out,
            "RECOVERED: within {:e} of the fixed point from stride {strides} on (confirmed over {} strides).",
            e.tol,
            perturb::CONFIRM_STRIDES
        )?,
        Outcome::NotRecovered { strides, deviation } => writeln!(
            out,
            "NOT RECOVERED after {strides} strides (last |Δ|max = {deviation:.2e}); raise --max-strides or --tol."
        )?,
        Outcome::Failed(f) => {
            writeln!(
                out,
                "FAILED in stride {} after the perturbation{}: {}.",
                f.stride,
                if f.t.is_finite() {
                    format!(" (t = {:.4} s)", f.t)
                } else {
                    String::new()
                },
                f.message,
            )?;
            if !f.detail.is_empty() {
                writeln!(out, "  simulator: {}", f.detail)?;
            }
            writeln!(
                out,
                "  Try a smaller perturbation{}.",
                if e.controller { "" } else { " or --controller" }
            )?
        }
    }
    Ok(())
}

fn sweep(a: &PerturbArgs, e: Experiment, out: &mut dyn Write) -> Res<()> {
    for (name, v) in [
        ("--sweep-max", a.sweep_max),
        ("--sweep-increment", a.sweep_increment),
        ("--sweep-resolution", a.sweep_resolution),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("{name} must be a finite length > 0 in cm, got {v}").into());
        }
    }
    if a.sweep_increment > a.sweep_max {
        return Err(format!(
            "empty sweep: --sweep-increment {} cm is larger than --sweep-max {} cm",
            a.sweep_increment, a.sweep_max
        )
        .into());
    }
    let s = StepSweep {
        max: a.sweep_max / 100.0,
        increment: a.sweep_increment / 100.0,
        resolution: a.sweep_resolution / 100.0,
    };
    let bar = indicatif::ProgressBar::new(4 * perturb::sweep_runs(&s));
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} runs, ETA {eta}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    let mut results: Vec<(bool, bool, StepLimit)> = Vec::with_capacity(4);
    for controller in [false, true] {
        for down in [true, false] {
            bar.set_message(format!(
                "step {} {}",
                if down { "down" } else { "up" },
                if controller {
                    "controlled"
                } else {
                    "open loop"
                }
            ));
            let mut ex = e;
            ex.controller = controller;
            let limit = perturb::largest_step(&ex, down, s, &mut || bar.inc(1))?;
            results.push((controller, down, limit));
        }
    }
    bar.finish_and_clear();
    let figure = match &a.figure {
        Some(f) => {
            let modes = [false, true]
                .into_iter()
                .filter_map(|controller| {
                    let get = |down: bool| {
                        results
                            .iter()
                            .find(|(c, d, _)| *c == controller && *d == down)
                            .map(|(_, _, l)| l.clone())
                    };
                    Some(SweepMode {
                        controller,
                        down: get(true)?,
                        up: get(false)?,
                    })
                })
                .collect();
            let fig = SweepFigure::new(
                &e.params,
                a.at_stride,
                a.max_strides,
                a.tol,
                s.resolution,
                modes,
            );
            Some(save_figure(&fig, &fig.title, f, a)?)
        }
        None => None,
    };
    let cm = |m: f64| m * 100.0;
    if a.json {
        let mut obj = serde_json::Map::new();
        for (controller, down, l) in &results {
            let key = format!(
                "{}_{}",
                if *controller {
                    "controller"
                } else {
                    "open_loop"
                },
                if *down { "step_down" } else { "step_up" }
            );
            obj.insert(
                key,
                json!({
                    "largest_survived_cm": cm(l.largest_survived),
                    "first_failure": l.first_failure.as_ref().map(|(h, f)| {
                        let mut v = failure_json(f);
                        if let Value::Object(o) = &mut v {
                            o.insert("height_cm".into(), json!(cm(*h)));
                        }
                        v
                    }),
                }),
            );
        }
        obj.insert(
            "sweep".into(),
            json!({
                "max_cm": a.sweep_max,
                "increment_cm": a.sweep_increment,
                "resolution_cm": a.sweep_resolution,
                "at_stride": a.at_stride,
                "max_strides": a.max_strides,
            }),
        );
        if let Some(fig) = figure {
            obj.insert("figure".into(), fig);
        }
        writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&Value::Object(obj))?
        )?;
        return Ok(());
    }
    writeln!(
        out,
        "Largest ground step survived ({} strides after the step, 0 < step ≤ {} cm, resolution {} cm)",
        a.max_strides, a.sweep_max, a.sweep_resolution
    )?;
    writeln!(out, "  {:<11} {:>12} {:>12}", "", "step down", "step up")?;
    let get = |controller: bool, down: bool| {
        results
            .iter()
            .find(|(c, d, _)| *c == controller && *d == down)
            .map(|(_, _, l)| l)
    };
    let mode = |controller: bool| {
        if controller {
            "controller"
        } else {
            "open loop"
        }
    };
    for controller in [false, true] {
        if let (Some(dn), Some(up)) = (get(controller, true), get(controller, false)) {
            writeln!(
                out,
                "  {:<11} {:>9.2} cm {:>9.2} cm",
                mode(controller),
                cm(dn.largest_survived),
                cm(up.largest_survived)
            )?;
        }
    }
    writeln!(out, "First failures:")?;
    for (controller, down, l) in &results {
        let what = format!(
            "{}, step {}",
            mode(*controller),
            if *down { "down" } else { "up" }
        );
        match &l.first_failure {
            Some((h, f)) => writeln!(
                out,
                "  {what} {:.2} cm: {} in stride {}",
                cm(*h),
                f.message.split(':').next().unwrap_or("failed"),
                f.stride
            )?,
            None => writeln!(out, "  {what}: none up to {} cm", a.sweep_max)?,
        }
    }
    write_figure(out, figure.as_ref())?;
    Ok(())
}
