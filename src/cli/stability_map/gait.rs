//! `stability-map gait`: the quartic model designed by §V-A over speed × contact time.

use super::MapOutput;
use super::output::{check_outputs, with_progress};
use super::quartic::{DisturbArgs, QuarticLabels, quartic_report};
use crate::analysis::stability_map::{Axis, quartic_cell};
use crate::model::parameterization::GaitSpec;
use clap::Args;
use std::io::Write;

/// Arguments of `stability-map gait`.
// The field docs are the `--help` text, printed as written: units stay in brackets there.
#[allow(rustdoc::broken_intra_doc_links)]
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

/// Runs `stability-map gait`.
pub(super) fn run(a: GaitMapArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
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
