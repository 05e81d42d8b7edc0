//! Leg force against time and against compression on the limit cycle, for several energy
//! regulations ε (quartic Fig. 8).

use super::FigureDataError;
use crate::analysis::fixed_point;
use crate::integrate::Tolerance;
use crate::model::running::RunningParams;
use crate::sim::{EventKind, Phase, RunningSim};

/// The stance of one limit cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceLoop {
    /// Energy regulation ε (1/m²).
    pub energy_regulation: f64,
    /// Stride period T* (s).
    pub period: f64,
    /// Peak leg force f_max (N).
    pub peak_force: f64,
    /// (time since touchdown (s), leg force ‖f‖ (N)) every 0.2 ms of the first stance, from
    /// (0, 0) at the touchdown to (t_c, 0) at the liftoff.
    pub force_time: Vec<(f64, f64)>,
    /// (compression Δℓ (m), ‖f‖ (N)) at the same instants, closed by (0, 0) at both ends.
    pub force_compression: Vec<(f64, f64)>,
}

/// The force loops of a gait for ε = 1, 5, 15, 30 1/m².
#[derive(Clone, Debug, PartialEq)]
pub struct ForceLoops {
    /// The gait whose ε is swept.
    pub base: RunningParams,
    /// One loop per ε.
    pub loops: Vec<ForceLoop>,
}

/// Fig. 8 for the gait `base`, each ε simulated from the apex of its limit cycle.
pub fn force_loops(base: RunningParams) -> Result<ForceLoops, FigureDataError> {
    let mut loops = Vec::new();
    for eps in [1.0, 5.0, 15.0, 30.0] {
        let p = RunningParams {
            energy_regulation: eps,
            ..base
        }
        .validated()?;
        let lc = fixed_point(p, None)?;
        let mut sim = RunningSim::at_apex(
            p,
            0.0,
            lc.fixed_point[1],
            lc.apex_height,
            Tolerance::DEFAULT,
        )?;
        let dt = 2e-4;
        let mut events = Vec::with_capacity(8);
        let (mut t_td, mut done) = (None, false);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let mut k = 0u64;
        while !done && k < 100_000 {
            k += 1;
            events.clear();
            sim.advance_to(k as f64 * dt, &mut events)?;
            for e in &events {
                match e.kind {
                    EventKind::Touchdown if t_td.is_none() => {
                        t_td = Some(e.t);
                        a.push((0.0, 0.0));
                        b.push((0.0, 0.0));
                    }
                    EventKind::Liftoff if t_td.is_some() => {
                        if let Some(t0) = t_td {
                            a.push((e.t - t0, 0.0));
                        }
                        b.push((0.0, 0.0));
                        done = true;
                    }
                    EventKind::Fall => {
                        return Err(FigureDataError::Fell {
                            energy_regulation: eps,
                        });
                    }
                    _ => {}
                }
            }
            let s = sim.sample();
            if let (Some(t0), Phase::Stance, false) = (t_td, s.phase, done) {
                let f = s.force.norm();
                a.push((s.t - t0, f));
                b.push((s.compression, f));
            }
        }
        loops.push(ForceLoop {
            energy_regulation: eps,
            period: lc.metrics.period,
            peak_force: lc.metrics.peak_force,
            force_time: a,
            force_compression: b,
        });
    }
    Ok(ForceLoops { base, loops })
}
