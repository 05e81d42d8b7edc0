//! `quartic_gait simulate`: strides from the limit cycle as a CSV time series with the events,
//! and optionally a rosbag2 of what the node would publish.

use super::bag;
use super::param_args::ParamArgs;
use crate::analysis::fixed_point;
use crate::integrate::Tolerance;
use crate::sim::{EventKind, Phase, RunningSim};
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `simulate`.
// The field docs are the `--help` text, printed as written: units stay in brackets there.
#[allow(rustdoc::broken_intra_doc_links)]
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

/// Runs `simulate`.
pub(crate) fn run(a: SimulateArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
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
