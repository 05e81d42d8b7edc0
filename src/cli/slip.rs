//! `quartic_gait slip`: the spring-mass baseline of Geyer, Seyfarth & Blickhan (2005) — step
//! counts of Fig. 5 (numerical or with the approximate map, eq. 26) and the a = 0 fixed point
//! (eqs. 30, 32–34).

use crate::analysis::slip::{
    ApexReturnMap, NumericalSlipMap, STABLE_STEPS, StepCount, StepOutcome, count_steps,
};
use crate::analysis::slip_approx::{ApproxSlipMap, a0_fixed_point};
use crate::integrate::Tolerance;
use crate::model::check;
use crate::model::slip::SlipParams;
use clap::{Args, Subcommand};
use serde_json::json;
use std::io::Write;

/// Arguments of `slip`.
#[derive(Args, Debug)]
pub struct SlipArgs {
    /// What to compute.
    #[command(subcommand)]
    pub command: SlipCommand,
}

/// Subcommands of `slip`.
#[derive(Subcommand, Debug)]
pub enum SlipCommand {
    /// Successful steps from the apex y0 = ℓ0 at speed ẋ0 (Fig. 5; stable = more than 24).
    Steps(StepsArgs),
    /// The a = 0 stiffness and fixed point for an angle of attack and energy (eqs. 30, 32–34).
    A0(A0Args),
}

/// Arguments of `slip steps`.
// The field docs are the `--help` text, printed as written: units stay in brackets there.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Args, Debug)]
pub struct StepsArgs {
    /// Leg stiffness k [N/m].
    #[arg(long, allow_hyphen_values = true)]
    pub stiffness: f64,
    /// Angle of attack α0 [deg], in (0, 90).
    #[arg(long, allow_hyphen_values = true)]
    pub angle: f64,
    /// Forward speed ẋ0 at the first apex y0 = ℓ0 [m/s]; fixes E_s = m/2·ẋ0² + m·g·ℓ0.
    #[arg(long, allow_hyphen_values = true)]
    pub speed: f64,
    /// Mass m [kg].
    #[arg(long, default_value_t = 80.0, allow_hyphen_values = true)]
    pub mass: f64,
    /// Leg rest length ℓ0 [m].
    #[arg(long = "leg-length", default_value_t = 1.0, allow_hyphen_values = true)]
    pub leg_length: f64,
    /// Gravity g [m/s²].
    #[arg(long, default_value_t = 9.81, allow_hyphen_values = true)]
    pub gravity: f64,
    /// Use the approximate apex return map (eq. 26) instead of integrating the stance.
    #[arg(long)]
    pub approx: bool,
    /// Most steps to run (Fig. 5 stops after 24 + 1).
    #[arg(long = "max-steps", default_value_t = STABLE_STEPS + 1)]
    pub max_steps: usize,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `slip a0`.
// The field docs are the `--help` text, printed as written: units stay in brackets there.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Args, Debug)]
pub struct A0Args {
    /// Angle of attack α0 [deg], in (0, 90).
    #[arg(long, allow_hyphen_values = true)]
    pub angle: f64,
    /// Dimensionless system energy Ẽs = E_s/(m·g·ℓ0), at least Ẽs_min(α0) of eq. (32).
    #[arg(long, allow_hyphen_values = true)]
    pub energy: f64,
    /// Mass m [kg] (to scale k̃ and y* to SI).
    #[arg(long, default_value_t = 80.0, allow_hyphen_values = true)]
    pub mass: f64,
    /// Leg rest length ℓ0 [m] (to scale k̃ and y* to SI).
    #[arg(long = "leg-length", default_value_t = 1.0, allow_hyphen_values = true)]
    pub leg_length: f64,
    /// Gravity g [m/s²].
    #[arg(long, default_value_t = 9.81, allow_hyphen_values = true)]
    pub gravity: f64,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `slip`.
pub fn run(a: SlipArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    match a.command {
        SlipCommand::Steps(a) => steps(a, out),
        SlipCommand::A0(a) => a0(a, out),
    }
}

fn steps(a: StepsArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    let p = SlipParams::with_degrees(a.mass, a.stiffness, a.leg_length, a.angle, a.gravity)?;
    if a.max_steps == 0 {
        return Err("--max-steps must be at least 1".into());
    }
    let y0 = p.leg_length;
    let mut heights = Vec::with_capacity(a.max_steps.min(10_000));
    let (count, energy): (StepCount, f64) = if a.approx {
        let m = ApproxSlipMap::from_apex(p, y0, a.speed)?;
        (
            count_steps(&m, y0, a.max_steps, &mut |y| heights.push(y))?,
            m.energy(),
        )
    } else {
        let m = NumericalSlipMap::from_apex(p, y0, a.speed, Tolerance::DEFAULT)?;
        (
            count_steps(&m, y0, a.max_steps, &mut |y| heights.push(y))?,
            m.energy(),
        )
    };
    let method = if a.approx {
        "approximate (eq. 26)"
    } else {
        "numerical (DOP853)"
    };
    if a.json {
        let v = json!({
            "method": if a.approx { "approximate" } else { "numerical" },
            "steps": count.steps,
            "stable": count.stable(),
            "max_steps": a.max_steps,
            "apex_heights": heights,
            "stopped_by": count.failure,
            "initial_apex_height": y0,
            "speed": a.speed,
            "energy": energy,
            "dimensionless_energy": p.dimensionless_energy(energy),
            "dimensionless_stiffness": p.dimensionless_stiffness(),
            "params": p,
        });
        writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
        return Ok(());
    }
    writeln!(
        out,
        "Spring-mass running (Geyer et al. 2005, Fig. 5), {method} apex map"
    )?;
    writeln!(
        out,
        "  k = {} N/m (k̃ = {:.3}), α0 = {}°, m = {} kg, ℓ0 = {} m, g = {} m/s²",
        p.stiffness,
        p.dimensionless_stiffness(),
        a.angle,
        p.mass,
        p.leg_length,
        p.gravity
    )?;
    writeln!(
        out,
        "  from y0 = ℓ0 at ẋ0 = {} m/s: E_s = {:.2} J (Ẽs = {:.4}), landing height ℓ0·sin α0 = {:.4} m",
        a.speed,
        energy,
        p.dimensionless_energy(energy),
        p.touchdown_height()
    )?;
    writeln!(out, "  {:>5}  {:>12}", "step", "apex y [m]")?;
    for (i, y) in heights.iter().enumerate() {
        writeln!(out, "  {:>5}  {:>12.6}", i + 1, y)?;
    }
    writeln!(
        out,
        "  steps: {} ({})",
        count.steps,
        if count.stable() {
            "stable: more than 24"
        } else {
            "not stable"
        }
    )?;
    match count.failure {
        Some(f) => writeln!(out, "  stopped by: {f}")?,
        None => writeln!(out, "  stopped at --max-steps {}", a.max_steps)?,
    }
    Ok(())
}

fn a0(a: A0Args, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    check("energy", a.energy, a.energy > 0.0, "must be > 0")?;
    // Validates m, ℓ0, g and α0 (the stiffness is a placeholder until k̃ is known).
    let probe = SlipParams::with_degrees(a.mass, 1.0, a.leg_length, a.angle, a.gravity)?;
    let fp = a0_fixed_point(probe.angle_of_attack, a.energy)?;
    let k = SlipParams::stiffness_from_dimensionless(fp.k_tilde, a.mass, a.leg_length, a.gravity);
    let p = SlipParams {
        stiffness: k,
        ..probe
    }
    .validated()?;
    let e_s = a.energy * p.mass * p.gravity * p.leg_length;
    let y = fp.apex_height * p.leg_length;
    // The slope ∂y* of the approximate map (eq. 26) at the fixed point, by central differences.
    let map = ApproxSlipMap::new(p, e_s)?;
    let h = 1e-6 * p.leg_length;
    let slope = match (map.next_apex(y + h), map.next_apex(y - h)) {
        (StepOutcome::Apex(u), StepOutcome::Apex(d)) => Some((u - d) / (2.0 * h)),
        _ => None,
    };
    let speed = p.apex_speed(e_s, y);
    if a.json {
        let v = json!({
            "angle_deg": a.angle,
            "dimensionless_energy": a.energy,
            "min_dimensionless_energy": fp.min_energy,
            "k_tilde": fp.k_tilde,
            "min_k_tilde": fp.min_k_tilde,
            "stiffness": k,
            "fixed_point": y,
            "fixed_point_over_leg_length": fp.apex_height,
            "fixed_point_speed": speed,
            "swept_angle_deg": fp.swept_angle.to_degrees(),
            "energy": e_s,
            "approx_map_slope": slope,
            "stable": slope.map(|s| s.abs() < 1.0),
            "mass": p.mass,
            "leg_length": p.leg_length,
            "gravity": p.gravity,
        });
        writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
        return Ok(());
    }
    writeln!(
        out,
        "Spring-mass running, the special case a = 0 (Geyer et al. 2005, §4.3)"
    )?;
    writeln!(
        out,
        "  α0 = {}°, Ẽs = {} (E_s = {:.2} J for m = {} kg, ℓ0 = {} m, g = {} m/s²)",
        a.angle, a.energy, e_s, p.mass, p.leg_length, p.gravity
    )?;
    let fmt_opt = |v: Option<f64>, d: usize| v.map_or("—".to_string(), |v| format!("{v:.d$}"));
    let rows: [(&str, String); 9] = [
        ("Ẽs_min (eq. 32)", format!("{:.4}", fp.min_energy)),
        ("k̃ (eq. 33)", format!("{:.4}", fp.k_tilde)),
        ("k̃_min (eq. 34)", format!("{:.4}", fp.min_k_tilde)),
        ("k [N/m]", format!("{k:.1}")),
        ("y*/ℓ0 (eq. 30)", format!("{:.4}", fp.apex_height)),
        ("y* [m]", format!("{y:.4}")),
        ("ẋ* [m/s]", fmt_opt(speed, 4)),
        (
            "Δφ [deg] (eq. 28)",
            format!("{:.3}", fp.swept_angle.to_degrees()),
        ),
        ("∂y* of eq. (26)", fmt_opt(slope, 4)),
    ];
    for (k, v) in rows {
        writeln!(out, "  {k:<20} {v:>10}")?;
    }
    Ok(())
}
