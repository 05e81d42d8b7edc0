//! `quartic_gait hopper`: the periodic orbit of the Zelei–Insperger two-mass hopper and its
//! stability (M of eq. 20, its multipliers μ, the monodromy of eq. 23 and its multipliers ν).

use crate::analysis::floquet::Multiplier;
use crate::analysis::hopper::{HopperOrbit, periodic_orbit};
use crate::model::two_mass_hopper::TwoMassHopper;
use clap::Args;
use serde_json::{Value, json};
use std::io::Write;

/// Arguments of `hopper` (defaults: the paper's §4.1 example).
// The field docs are the `--help` text, printed as written: units stay in brackets there.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Args, Debug)]
pub struct HopperArgs {
    /// Total mass m [kg].
    #[arg(long, default_value_t = TwoMassHopper::PAPER.mass, allow_hyphen_values = true)]
    pub mass: f64,
    /// Mass ratio μ = m₁/m of the upper particle, in (0, 1).
    #[arg(long = "mass-ratio", default_value_t = TwoMassHopper::PAPER.mass_ratio, allow_hyphen_values = true)]
    pub mass_ratio: f64,
    /// Spring stiffness k [N/m].
    #[arg(long, default_value_t = TwoMassHopper::PAPER.stiffness, allow_hyphen_values = true)]
    pub stiffness: f64,
    /// Flight-phase damping d_F [N·s/m].
    #[arg(long = "damping-flight", default_value_t = TwoMassHopper::PAPER.damping_flight, allow_hyphen_values = true)]
    pub damping_flight: f64,
    /// Ground-phase damping d_G [N·s/m] (negative injects energy).
    #[arg(long = "damping-ground", default_value_t = TwoMassHopper::PAPER.damping_ground, allow_hyphen_values = true)]
    pub damping_ground: f64,
    /// Spring rest length L₀ [m].
    #[arg(long = "leg-length", default_value_t = TwoMassHopper::PAPER.leg_length, allow_hyphen_values = true)]
    pub leg_length: f64,
    /// Gravity g [m/s²].
    #[arg(long, default_value_t = TwoMassHopper::PAPER.gravity, allow_hyphen_values = true)]
    pub gravity: f64,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

impl HopperArgs {
    fn params(&self) -> TwoMassHopper {
        TwoMassHopper {
            gravity: self.gravity,
            mass: self.mass,
            mass_ratio: self.mass_ratio,
            stiffness: self.stiffness,
            damping_flight: self.damping_flight,
            damping_ground: self.damping_ground,
            leg_length: self.leg_length,
        }
    }
}

/// A multiplier as a number when real, `{re, im}` when complex.
fn multiplier_json(m: &Multiplier) -> Value {
    if m.im == 0.0 {
        json!(m.re)
    } else {
        json!({ "re": m.re, "im": m.im })
    }
}

fn rows<const R: usize, const C: usize>(m: &nalgebra::SMatrix<f64, R, C>) -> Value {
    Value::Array(
        (0..R)
            .map(|i| Value::Array((0..C).map(|j| json!(m[(i, j)])).collect()))
            .collect(),
    )
}

fn orbit_json(o: &HopperOrbit) -> Value {
    let p = &o.params;
    json!({
        "parameters": {
            "gravity": p.gravity,
            "mass": p.mass,
            "mass_ratio": p.mass_ratio,
            "stiffness": p.stiffness,
            "damping_flight": p.damping_flight,
            "damping_ground": p.damping_ground,
            "leg_length": p.leg_length,
        },
        "fixed_point": [o.fixed_point[0], o.fixed_point[1]],
        "period": o.period.period,
        "touchdown_time": o.period.touchdown_time,
        "M": rows(&o.return_map_jacobian),
        "multipliers": o.multipliers.iter().map(multiplier_json).collect::<Vec<_>>(),
        "monodromy": rows(&o.period.monodromy),
        "monodromy_multipliers": o.monodromy_multipliers.iter().map(multiplier_json).collect::<Vec<_>>(),
        "stable": o.is_stable(),
        "newton_residual": o.residual,
        "newton_iterations": o.newton_iterations,
    })
}

fn fmt_multiplier(m: &Multiplier) -> String {
    if m.im == 0.0 {
        format!("{:.6}", m.re)
    } else {
        format!("{:.6}{:+.6}i", m.re, m.im)
    }
}

/// Runs `hopper`.
pub fn run(a: HopperArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    let o = periodic_orbit(&a.params(), None)?;
    if a.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&orbit_json(&o))?)?;
        return Ok(());
    }
    let p = &o.params;
    writeln!(
        out,
        "Two-mass hopper with inelastic impact (Zelei & Insperger): periodic orbit from liftoff"
    )?;
    writeln!(
        out,
        "  parameters: m = {} kg, μ = {}, k = {} N/m, d_F = {} N·s/m, d_G = {} N·s/m, L₀ = {} m, g = {} m/s²",
        p.mass,
        p.mass_ratio,
        p.stiffness,
        p.damping_flight,
        p.damping_ground,
        p.leg_length,
        p.gravity
    )?;
    let u = o.fixed_point;
    let table: [(&str, String); 5] = [
        ("z₁* [m]", format!("{:.6}", u[0])),
        ("ż₁* [m/s]", format!("{:.6}", u[1])),
        ("t_F2G [s]", format!("{:.6}", o.period.touchdown_time)),
        ("T [s]", format!("{:.6}", o.period.period)),
        (
            "stable",
            (if o.is_stable() { "yes" } else { "no" }).to_string(),
        ),
    ];
    for (k, v) in table {
        writeln!(out, "  {k:<12} {v:>12}")?;
    }
    let m = o.return_map_jacobian;
    writeln!(out, "  M = J + I (eq. 20):")?;
    for i in 0..2 {
        writeln!(out, "    [{:>12.6} {:>12.6}]", m[(i, 0)], m[(i, 1)])?;
    }
    let mu: Vec<String> = o.multipliers.iter().map(fmt_multiplier).collect();
    writeln!(out, "  multipliers μ of M (eq. 29): [{}]", mu.join(", "))?;
    let phi = o.period.monodromy;
    writeln!(out, "  monodromy Φ̃(t_G2F) (eq. 23):")?;
    for i in 0..4 {
        writeln!(
            out,
            "    [{:>10.4} {:>10.4} {:>10.4} {:>10.4}]",
            phi[(i, 0)],
            phi[(i, 1)],
            phi[(i, 2)],
            phi[(i, 3)]
        )?;
    }
    let nu: Vec<String> = o.monodromy_multipliers.iter().map(fmt_multiplier).collect();
    writeln!(out, "  Floquet multipliers ν (eq. 30): [{}]", nu.join(", "))?;
    writeln!(
        out,
        "  Newton residual ‖F‖ = {:.1e} after {} iterations",
        o.residual, o.newton_iterations
    )?;
    Ok(())
}
