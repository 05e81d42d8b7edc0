//! `perturb --sweep-steps`: the largest ground step down and up survived, open loop and with
//! the controller; its table, JSON and figure.

use super::report::{failure_json, save_figure, write_figure};
use super::{PerturbArgs, Res};
use crate::analysis::perturb::{self, Experiment, StepLimit, StepSweep};
use crate::plot::perturb::{SweepFigure, SweepMode};
use serde_json::{Value, json};
use std::io::Write;

/// Runs the step sweep of `a` on the experiment `e`.
pub(super) fn run(a: &PerturbArgs, e: Experiment, out: &mut dyn Write) -> Res<()> {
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
