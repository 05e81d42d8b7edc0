//! `quartic_gait speed-regulate`: the amplitude δ whose limit cycle runs at a target speed
//! (§V-B).

use super::cycle_report::{add_stability, limit_cycle_json, write_stability};
use super::param_args::ParamArgs;
use crate::analysis::regulation::amplitude_for_speed;
use clap::Args;
use serde_json::{Value, json};
use std::io::Write;

/// Arguments of `speed-regulate`.
// The field docs are the `--help` text, printed as written: units stay in brackets there.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Args, Debug)]
pub struct SpeedRegulateArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub params: ParamArgs,
    /// Target forward speed [m/s].
    #[arg(long = "target-speed")]
    pub target_speed: f64,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `speed-regulate`.
pub(crate) fn run(
    a: SpeedRegulateArgs,
    out: &mut dyn Write,
) -> Result<(), Box<dyn std::error::Error>> {
    let p = a.params.running_params()?;
    let g = amplitude_for_speed(&p, a.target_speed)?;
    let mut obj = limit_cycle_json(&g.cycle);
    obj.insert("amplitude".into(), json!(g.params.amplitude));
    obj.insert("dspeed_damplitude".into(), json!(g.sensitivity[0]));
    add_stability(&mut obj, &g.stability);
    if a.json {
        writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&Value::Object(obj))?
        )?;
        return Ok(());
    }
    let m = &g.cycle.metrics;
    writeln!(out, "Speed regulation by δ: target {} m/s", a.target_speed)?;
    writeln!(
        out,
        "  δ = {:.6} m  (d ẋ*/dδ = {:.3} m/s per m)",
        g.params.amplitude, g.sensitivity[0]
    )?;
    writeln!(
        out,
        "  ẋ* = {:.6} m/s, T* = {:.2} ms, t_c = {:.2} ms, DF = {:.4}, f_max = {:.1} N, α_o = {:.2}°, v_y = {:.4} m/s, Δℓ = {:.2} cm",
        g.cycle.fixed_point[1],
        m.period * 1e3,
        m.contact_time * 1e3,
        m.duty_factor,
        m.peak_force,
        m.touchdown_angle_deg,
        m.touchdown_vy,
        m.max_compression * 100.0
    )?;
    write_stability(out, &g.stability)?;
    Ok(())
}
