//! The `quartic_gait` command-line tool: design a gait, find its limit cycle, simulate it.
//! All printing and file output of the library's tools lives here.

use crate::analysis::floquet::{ApexStability, Multiplier, apex_stability};
use crate::analysis::regulation::amplitude_for_speed;
use crate::analysis::{
    Convergence, LimitCycle, SHOOTING_TOLERANCE, fixed_point, iterate_from_touchdown,
};
use crate::config::{self, ConfigError};
use crate::integrate::Tolerance;
use crate::math::Vec2;
use crate::model::parameterization::{Design, GaitSpec};
use crate::model::running::RunningParams;
use crate::params::{ParameterValue, parse_override};
use crate::sim::{EventKind, Phase, RunningSim};
use clap::{Args, Parser, Subcommand};
use serde_json::{Value, json};
use std::io::Write;
use std::path::PathBuf;

mod hopper;
pub use hopper::HopperArgs;
pub mod bag;
pub mod perturb;
pub mod plot;
pub mod slip;
pub mod stability_map;

/// Command-line interface of `quartic_gait`.
#[derive(Parser, Debug)]
#[command(
    name = "quartic_gait",
    version,
    about = "Design, analyse and simulate the quartic running model"
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Parameterize the running model from gait numbers (§V-A, eqs. 16–23).
    Design(DesignArgs),
    /// Find the limit cycle (fixed point of the apex map) and its gait metrics.
    LimitCycle(LimitCycleArgs),
    /// Simulate strides and write the time series and events as CSV.
    Simulate(SimulateArgs),
    /// Find the amplitude δ whose limit cycle runs at a target speed (§V-B).
    SpeedRegulate(SpeedRegulateArgs),
    /// The spring-mass (SLIP) baseline of Geyer, Seyfarth & Blickhan (2005).
    Slip(slip::SlipArgs),
    /// Periodic orbit and Floquet multipliers of the Zelei–Insperger two-mass hopper.
    Hopper(hopper::HopperArgs),
    /// Draw a figure of the papers (PNG or SVG).
    Plot(plot::PlotArgs),
    /// Sweep two parameters: stability per cell, as a table, CSV and a heat map.
    StabilityMap(stability_map::StabilityMapArgs),
    /// Perturbation experiments: ground steps, pushes, parameter steps; strides to recover.
    Perturb(perturb::PerturbArgs),
}

/// Arguments of `speed-regulate`.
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

/// Parameter sources shared by the subcommands.
#[derive(Args, Debug, Clone, Default)]
pub struct ParamArgs {
    /// ROS 2 parameter file (`quartic_gait_node: ros__parameters: …`); may repeat.
    #[arg(long = "params-file", value_name = "FILE")]
    pub params_file: Vec<PathBuf>,
    /// Override a parameter, `name:=value`; may repeat.
    #[arg(short = 'p', value_name = "NAME:=VALUE", value_parser = parse_param_override)]
    pub param: Vec<(String, ParameterValue)>,
}

fn parse_param_override(s: &str) -> Result<(String, ParameterValue), String> {
    parse_override(s).map_err(|e| e.to_string())
}

impl ParamArgs {
    /// The validated model parameters.
    pub fn running_params(&self) -> Result<RunningParams, ConfigError> {
        let set = config::layered(
            &self.params_file,
            &self.param,
            &format!("/{}", config::NODE_NAME),
        )?;
        config::running_params(&set, &[])
    }
}

/// Arguments of `design`.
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

/// Arguments of `simulate`.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    #[allow(missing_docs)]
    pub params: ParamArgs,
    /// Strides to simulate (apex to apex), starting on the limit cycle.
    #[arg(long)]
    pub strides: usize,
    /// Sample interval of the time series [s].
    #[arg(long, default_value_t = 1e-3)]
    pub dt: f64,
    /// Output CSV file (`-` for standard output).
    #[arg(long, required_unless_present = "bag")]
    pub csv: Option<PathBuf>,
    /// Also (or instead) write a rosbag2 directory (MCAP) of what the node would publish.
    #[arg(long, value_name = "DIR")]
    pub bag: Option<PathBuf>,
    #[command(flatten)]
    #[allow(missing_docs)]
    pub bag_options: bag::BagArgs,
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

/// Runs the tool; returns the process exit code.
pub fn run(cli: Cli, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    match cli.command {
        Command::Design(a) => design(a, out),
        Command::LimitCycle(a) => limit_cycle(a, out),
        Command::Simulate(a) => simulate(a, out),
        Command::SpeedRegulate(a) => speed_regulate(a, out),
        Command::Slip(a) => slip::run(a, out),
        Command::Hopper(a) => hopper::run(a, out),
        Command::Plot(a) => plot::run(a, out),
        Command::StabilityMap(a) => stability_map::run(a, out),
        Command::Perturb(a) => perturb::run(a, out),
    }
}

fn design(a: DesignArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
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

fn state_json(x: &[f64]) -> Value {
    json!({ "x": x[0], "xdot": x[1], "y": x[2], "ydot": x[3] })
}

fn limit_cycle_json(lc: &LimitCycle) -> serde_json::Map<String, Value> {
    let m = &lc.metrics;
    let v = json!({
        "fixed_point": state_json(lc.fixed_point.as_slice()),
        "apex_height": lc.apex_height,
        "period": m.period,
        "contact_time": m.contact_time,
        "flight_time": m.flight_time,
        "duty_factor": m.duty_factor,
        "peak_force": m.peak_force,
        "touchdown_angle_deg": m.touchdown_angle_deg,
        "touchdown_vy": m.touchdown_vy,
        "max_compression": m.max_compression,
        "newton_residual": lc.residual,
    });
    match v {
        Value::Object(o) => o,
        _ => serde_json::Map::new(),
    }
}

fn limit_cycle(a: LimitCycleArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    let p = a.params.running_params()?;
    if !(a.tol >= 0.0 && a.tol.is_finite()) {
        return Err(format!("--tol must be a finite number ≥ 0, got {}", a.tol).into());
    }
    let iterated: Option<Convergence> = match a.iterate_from {
        Some(x0) => {
            if x0[0] != 0.0 || x0[2] != 0.0 {
                return Err("--iterate-from is a touchdown state: x and y are measured from the touchdown and must be 0".into());
            }
            Some(iterate_from_touchdown(
                p,
                Vec2::new(x0[1], x0[3]),
                a.tol,
                a.max_strides,
                Tolerance::DEFAULT,
            )?)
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

fn multiplier_json(m: &Multiplier) -> Value {
    if m.im == 0.0 {
        json!(m.re)
    } else {
        json!({ "re": m.re, "im": m.im })
    }
}

fn add_stability(obj: &mut serde_json::Map<String, Value>, st: &ApexStability) {
    let j = &st.jacobian;
    obj.insert(
        "floquet_multipliers".into(),
        Value::Array(st.multipliers.iter().map(multiplier_json).collect()),
    );
    obj.insert(
        "return_map_jacobian".into(),
        json!([[j[(0, 0)], j[(0, 1)]], [j[(1, 0)], j[(1, 1)]]]),
    );
}

fn write_stability(out: &mut dyn Write, st: &ApexStability) -> std::io::Result<()> {
    let [a, b] = st.multipliers;
    let f = |m: Multiplier| {
        if m.im == 0.0 {
            format!("{:.5}", m.re)
        } else {
            format!("{:.5} {:+.5}i", m.re, m.im)
        }
    };
    writeln!(
        out,
        "  Floquet multipliers of the apex map (ẋ, h): {}, {}  (|λ|max = {:.5})",
        f(a),
        f(b),
        a.modulus()
    )?;
    let j = &st.jacobian;
    writeln!(
        out,
        "  return-map Jacobian: [[{:.5}, {:.5}], [{:.5}, {:.5}]]",
        j[(0, 0)],
        j[(0, 1)],
        j[(1, 0)],
        j[(1, 1)]
    )
}

fn speed_regulate(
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

fn simulate(a: SimulateArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    let p = a.params.running_params()?;
    if !(a.dt > 0.0 && a.dt.is_finite()) {
        return Err(format!("--dt must be a positive number of seconds, got {}", a.dt).into());
    }
    if a.strides == 0 {
        return Err("--strides must be at least 1".into());
    }
    if let Some(dir) = &a.bag {
        let csv_on_stdout = a.csv.as_ref().is_some_and(|c| c.as_os_str() == "-");
        bag::write_bag(p, a.strides, a.dt, dir, &a.bag_options, csv_on_stdout, out)?;
    }
    let Some(csv) = &a.csv else {
        return Ok(());
    };
    let lc = fixed_point(p, None)?;
    let mut sim = RunningSim::at_apex(
        p,
        0.0,
        lc.fixed_point[1],
        lc.apex_height,
        Tolerance::DEFAULT,
    )?;
    let mut w: Box<dyn Write> = if csv.as_os_str() == "-" {
        Box::new(std::io::BufWriter::new(out))
    } else {
        let f = std::fs::File::create(csv)
            .map_err(|e| format!("cannot create {}: {e}", csv.display()))?;
        Box::new(std::io::BufWriter::new(f))
    };
    writeln!(
        w,
        "t,row,phase,stride,x,xdot,y,ydot,foot_x,foot_y,s,sdot,fx,fy"
    )?;
    let mut apexes = 0;
    let mut k: u64 = 0;
    let mut events = Vec::with_capacity(8);
    write_sample(&mut w, &sim, "sample")?;
    while apexes < a.strides {
        k += 1;
        events.clear();
        sim.advance_to(k as f64 * a.dt, &mut events)?;
        for e in &events {
            let name = event_name(e.kind);
            let phase = if matches!(
                e.kind,
                EventKind::Touchdown | EventKind::MaxCompression | EventKind::PeakForce
            ) {
                Phase::Stance
            } else {
                Phase::Flight
            };
            writeln!(
                w,
                "{},{name},{},{},{},{},{},{},{},{},,,,",
                e.t,
                phase_name(phase),
                e.stride,
                e.x[0],
                e.x[1],
                e.x[2],
                e.x[3],
                e.foot.x,
                e.foot.y
            )?;
            if e.kind == EventKind::Apex {
                apexes += 1;
            }
        }
        write_sample(&mut w, &sim, "sample")?;
    }
    w.flush()?;
    Ok(())
}

fn write_sample(w: &mut dyn Write, sim: &RunningSim, row: &str) -> std::io::Result<()> {
    let s = sim.sample();
    writeln!(
        w,
        "{},{row},{},{},{},{},{},{},{},{},{},{},{},{}",
        s.t,
        phase_name(s.phase),
        s.stride,
        s.x[0],
        s.x[1],
        s.x[2],
        s.x[3],
        s.foot.x,
        s.foot.y,
        s.compression,
        s.compression_rate,
        s.force.x,
        s.force.y
    )
}

fn phase_name(p: Phase) -> &'static str {
    match p {
        Phase::Flight => "flight",
        Phase::Stance => "stance",
    }
}

fn event_name(k: EventKind) -> &'static str {
    match k {
        EventKind::Touchdown => "touchdown",
        EventKind::MaxCompression => "max_compression",
        EventKind::PeakForce => "peak_force",
        EventKind::Liftoff => "liftoff",
        EventKind::Apex => "apex",
        EventKind::Fall => "fall",
    }
}
