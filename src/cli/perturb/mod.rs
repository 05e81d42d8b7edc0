//! `perturb`: ground steps, pushes and parameter steps on the limit cycle; strides to recover
//! or the failure; `--sweep-steps` for the largest step down and up survived; `--figure`.
//! The arguments (`args`), one experiment (here), its report (`report`), the step sweep
//! (`sweep`).

use super::ParamArgs;
use crate::analysis::perturb::{self, Experiment, Perturbation, PushPhase};
use crate::math::Vec2;
use crate::plot;
use crate::plot::perturb::RecoveryFigure;
use serde_json::{Value, json};
use std::io::Write;

mod args;
mod report;
mod sweep;

pub use args::{PerturbArgs, PhaseArg};
use report::{report_json, save_figure, write_figure, write_report};

/// The result of the steps of `perturb`.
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
        return sweep::run(&a, e, out);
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
