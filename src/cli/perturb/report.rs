//! The report of `perturb`: JSON and text, and the figure file with its description.

use super::{PerturbArgs, Res};
use crate::analysis::perturb::{self, Experiment, Failure, Outcome, Report};
use crate::plot::{self, Figure, Format};
use serde_json::{Value, json};
use std::io::Write;

/// Renders `fig` to `path` with the size options of `a`; the JSON description of the file.
pub(super) fn save_figure(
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
pub(super) fn write_figure(out: &mut dyn Write, fig: Option<&Value>) -> Res<()> {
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

/// One experiment's outcome and apexes as JSON.
pub(super) fn report_json(r: &Report) -> Value {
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

/// A failure as JSON (`t` null when it has none).
pub(super) fn failure_json(f: &Failure) -> Value {
    json!({
        "stride": f.stride,
        "t": if f.t.is_finite() { json!(f.t) } else { Value::Null },
        "kind": f.kind,
        "message": f.message,
        "detail": f.detail,
    })
}

/// The apex table and the outcome of one experiment, in words.
pub(super) fn write_report(out: &mut dyn Write, what: &str, e: &Experiment, r: &Report) -> Res<()> {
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
