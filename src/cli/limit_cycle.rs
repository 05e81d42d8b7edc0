//! `quartic_gait limit-cycle`: the fixed point of the apex map, its gait metrics and
//! multipliers, and optionally the Table I iteration from a touchdown state.

use super::cycle_report::{add_stability, limit_cycle_json, state_json, write_stability};
use super::param_args::ParamArgs;
use crate::analysis::floquet::apex_stability;
use crate::analysis::{
    AnalysisError, Convergence, SHOOTING_TOLERANCE, fixed_point, iterate_from_touchdown,
};
use crate::integrate::Tolerance;
use crate::math::Vec2;
use clap::Args;
use serde_json::{Value, json};
use std::io::Write;

/// Arguments of `limit-cycle`.
#[derive(Args, Debug)]
pub struct LimitCycleArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub params: ParamArgs,
    /// Also iterate the apex map from this touchdown state X0 = x,xdot,y,ydot (Table I protocol).
    #[arg(long = "iterate-from", value_name = "X,XDOT,Y,YDOT", value_parser = parse_state, allow_hyphen_values = true)]
    pub iterate_from: Option<[f64; 4]>,
    /// Stopping rule ‖X_k − X_{k−1}‖ < tol (0: run exactly --max-strides).
    #[arg(long, default_value_t = 1e-4)]
    pub tol: f64,
    /// Most strides to iterate.
    #[arg(long = "max-strides", default_value_t = 10_000)]
    pub max_strides: usize,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

fn parse_state(s: &str) -> Result<[f64; 4], String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>().map_err(|e| format!("`{x}`: {e}")))
        .collect::<Result<_, _>>()?;
    match <[f64; 4]>::try_from(v) {
        Ok(a) if a.iter().all(|x| x.is_finite()) => Ok(a),
        _ => Err("expected four finite numbers x,xdot,y,ydot".into()),
    }
}

/// The library's error names the parameter (`max_strides`); the command line names its flag.
fn with_flag_names(e: AnalysisError) -> Box<dyn std::error::Error> {
    match e {
        AnalysisError::NotConverged { .. } => e
            .to_string()
            .replace("`max_strides`", "--max-strides")
            .into(),
        e => e.into(),
    }
}

/// Runs `limit-cycle`.
pub(crate) fn run(
    a: LimitCycleArgs,
    out: &mut dyn Write,
) -> Result<(), Box<dyn std::error::Error>> {
    let p = a.params.running_params()?;
    if !(a.tol >= 0.0 && a.tol.is_finite()) {
        return Err(format!("--tol must be a finite number ≥ 0, got {}", a.tol).into());
    }
    let iterated: Option<Convergence> = match a.iterate_from {
        Some(x0) => {
            if x0[0] != 0.0 || x0[2] != 0.0 {
                return Err("--iterate-from is a touchdown state: x and y are measured from the touchdown and must be 0".into());
            }
            Some(
                iterate_from_touchdown(
                    p,
                    Vec2::new(x0[1], x0[3]),
                    a.tol,
                    a.max_strides,
                    Tolerance::DEFAULT,
                )
                .map_err(with_flag_names)?,
            )
        }
        None => None,
    };
    let lc = fixed_point(p, None)?;
    let st = apex_stability(&p, lc.fixed_point[1], lc.apex_height, SHOOTING_TOLERANCE)?;
    let mut obj = limit_cycle_json(&lc);
    add_stability(&mut obj, &st);
    if let Some(c) = &iterated {
        obj.insert("strides_to_converge".into(), json!(c.strides));
        obj.insert("stopping_state".into(), state_json(c.state.as_slice()));
        obj.insert("stopping_period".into(), json!(c.period));
        obj.insert("stopping_error".into(), json!(c.error));
    }
    if a.json {
        writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&Value::Object(obj))?
        )?;
        return Ok(());
    }
    let m = &lc.metrics;
    writeln!(
        out,
        "Limit cycle of the quartic running model (fixed point of the apex map, §V)"
    )?;
    writeln!(
        out,
        "  parameters: m = {} kg, ℓ0 = {} m, k = {} N/m, ε = {} 1/m², δ = {} m, μ = {}, g = {} m/s²",
        p.mass, p.leg_length, p.stiffness, p.energy_regulation, p.amplitude, p.vbla_mu, p.gravity
    )?;
    let x = lc.fixed_point;
    let rows: [(&str, String); 12] = [
        ("x* [m]", format!("{:.4}", x[0])),
        ("ẋ* [m/s]", format!("{:.4}", x[1])),
        ("y* [m]", format!("{:.4}", x[2])),
        ("apex height [m]", format!("{:.4}", lc.apex_height)),
        ("T* [ms]", format!("{:.2}", m.period * 1e3)),
        ("t_c [ms]", format!("{:.2}", m.contact_time * 1e3)),
        ("t_f [ms]", format!("{:.2}", m.flight_time * 1e3)),
        ("DF", format!("{:.4}", m.duty_factor)),
        ("f_max [N]", format!("{:.1}", m.peak_force)),
        ("α_o [deg]", format!("{:.2}", m.touchdown_angle_deg)),
        ("v_y(TD) [m/s]", format!("{:.4}", m.touchdown_vy)),
        ("Δℓ [cm]", format!("{:.2}", m.max_compression * 100.0)),
    ];
    for (k, v) in rows {
        writeln!(out, "  {k:<18} {v:>10}")?;
    }
    writeln!(
        out,
        "  Newton residual ‖F‖ = {:.1e} after {} iterations",
        lc.residual, lc.newton_iterations
    )?;
    write_stability(out, &st)?;
    if let Some(c) = iterated {
        writeln!(
            out,
            "  iterated from the touchdown state: k = {} strides to ‖X_k − X_k−1‖ < {:e}; X_k = ({:.4}, {:.4}, {:.4}, {:.4}), T_k = {:.2} ms",
            c.strides,
            a.tol,
            c.state[0],
            c.state[1],
            c.state[2],
            c.state[3],
            c.period * 1e3
        )?;
    }
    Ok(())
}
