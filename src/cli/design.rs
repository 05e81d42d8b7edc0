//! `quartic_gait design`: the running model's parameters from gait numbers (§V-A), as a
//! parameter file or JSON.

use crate::config;
use crate::model::parameterization::{Design, GaitSpec};
use crate::model::running::RunningParams;
use clap::Args;
use serde_json::{Value, json};
use std::io::Write;

/// Arguments of `design`.
// The field docs are the `--help` text, printed as written: units stay in brackets there.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Args, Debug)]
pub struct DesignArgs {
    /// Desired forward speed v_d [m/s].
    #[arg(long)]
    pub speed: f64,
    /// Mass m [kg].
    #[arg(long)]
    pub mass: f64,
    /// Leg rest length ℓ0 [m].
    #[arg(long = "leg-length")]
    pub leg_length: f64,
    /// Contact time t_c [s].
    #[arg(long = "contact-time")]
    pub contact_time: f64,
    /// Duty factor DF = t_c / (2(t_c + t_f)).
    #[arg(long = "duty-factor")]
    pub duty_factor: f64,
    /// Energy regulation ε [1/m²] for the parameter file.
    #[arg(long = "energy-regulation", default_value_t = 5.0)]
    pub energy_regulation: f64,
    /// Gravity g [m/s²].
    #[arg(long, default_value_t = 9.81)]
    pub gravity: f64,
    /// Print one JSON object instead of a parameter file.
    #[arg(long)]
    pub json: bool,
}

/// Runs `design`.
pub(crate) fn run(a: DesignArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    let spec = GaitSpec {
        speed: a.speed,
        mass: a.mass,
        leg_length: a.leg_length,
        contact_time: a.contact_time,
        duty_factor: a.duty_factor,
        gravity: a.gravity,
    };
    let d = spec.design()?;
    let p = d.running_params(&spec, a.energy_regulation)?;
    if a.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&design_json(&d))?)?;
    } else {
        writeln!(out, "{}", params_yaml(&p, &spec, &d))?;
    }
    Ok(())
}

fn design_json(d: &Design) -> Value {
    json!({
        "f_max": d.f_max,
        "touchdown_angle_deg": d.touchdown_angle_deg,
        "touchdown_vy": d.touchdown_vy,
        "vbla_mu": d.vbla_mu,
        "max_compression": d.max_compression,
        "stiffness": d.stiffness,
        "omega": d.omega,
        "alpha": d.alpha,
        "amplitude": d.amplitude,
        "flight_time": d.flight_time,
    })
}

/// A parameter file in the ROS 2 form, with the design as comments.
fn params_yaml(p: &RunningParams, s: &GaitSpec, d: &Design) -> String {
    format!(
        "# quartic_gait design: v = {} m/s, m = {} kg, ℓ0 = {} m, t_c = {} s, DF = {}\n\
         # f_max = {:.1} N, α_o = {:.2}°, v_y(TD) = {:.4} m/s, Δℓ = {:.4} m, ω = {:.4} rad/s, α = {:.5} m\n\
         {}:\n  ros__parameters:\n    mass: {:?}\n    leg_length: {:?}\n    stiffness: {:?}\n    \
         energy_regulation: {:?}\n    amplitude: {:?}\n    vbla_mu: {:?}\n    gravity: {:?}",
        s.speed,
        s.mass,
        s.leg_length,
        s.contact_time,
        s.duty_factor,
        d.f_max,
        d.touchdown_angle_deg,
        d.touchdown_vy,
        d.max_compression,
        d.omega,
        d.alpha,
        config::NODE_NAME,
        p.mass,
        p.leg_length,
        p.stiffness,
        p.energy_regulation,
        p.amplitude,
        p.vbla_mu,
        p.gravity
    )
}
