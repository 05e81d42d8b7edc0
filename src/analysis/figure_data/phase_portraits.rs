//! Phase portraits of the quartic oscillator, eq. (2), with the Corollary 1 bounds (quartic
//! Fig. 2), and limit cycles of the accelerated oscillator, eq. (3), with the eq. (9)
//! amplitude (Fig. 3).

use super::FigureDataError;
use crate::integrate::{DenseIntegrator, DormandPrince54, Tolerance};
use crate::math::Vector;
use crate::model::VectorField;
use crate::model::closed_form::{
    corollary1_inner_radius, corollary1_outer_strip, linearized_amplitude,
};
use crate::model::oscillator::QuarticOscillator;
use std::f64::consts::PI;

/// One trajectory of a phase portrait.
#[derive(Clone, Debug, PartialEq)]
pub struct PhaseTrajectory {
    /// The start (x, dx/dτ).
    pub start: (f64, f64),
    /// (x, dx/dτ) every 0.01 of τ from the start.
    pub points: Vec<(f64, f64)>,
}

/// The phase portrait of eq. (2) for one ε (a panel of Fig. 2).
#[derive(Clone, Debug, PartialEq)]
pub struct OscillatorPortrait {
    /// Energy regulation ε.
    pub epsilon: f64,
    /// Amplitude parameter δ.
    pub delta: f64,
    /// The trajectories from three starts inside, between and outside the bounds.
    pub trajectories: Vec<PhaseTrajectory>,
    /// Corollary 1's inner bound: the circle x² + (dx/dτ)² = r².
    pub inner_radius: f64,
    /// Corollary 1's outer bound: the strip |x| ≤ s.
    pub outer_strip: f64,
    /// The amplitude of the linearization (eq. 9 with α = 0), given for ε < 1 where it holds.
    pub linearized_amplitude: Option<f64>,
}

/// One limit cycle of eq. (3).
#[derive(Clone, Debug, PartialEq)]
pub struct AcceleratedCycle {
    /// The acceleration α.
    pub alpha: f64,
    /// (x, dx/dτ) over the last two periods 2·2π of a run of τ = 120 from (α + 0.05, 0).
    pub cycle: Vec<(f64, f64)>,
    /// The eq. (9) amplitude A of the circle around (α, 0).
    pub linearized_amplitude: f64,
}

/// The limit cycles of eq. (3) for one ε (a panel of Fig. 3).
#[derive(Clone, Debug, PartialEq)]
pub struct AcceleratedPortrait {
    /// Energy regulation ε.
    pub epsilon: f64,
    /// Amplitude parameter δ.
    pub delta: f64,
    /// One cycle per α = 0, 0.15, 0.3.
    pub cycles: Vec<AcceleratedCycle>,
}

/// Samples the solution of `sys` from `x0` every `dt` on (0, t_end).
fn trajectory<S: VectorField<2>>(
    sys: &S,
    x0: Vector<2>,
    t_end: f64,
    dt: f64,
) -> Result<Vec<(f64, Vector<2>)>, FigureDataError> {
    let mut ig = DormandPrince54::<2>::new(Tolerance {
        rtol: 1e-10,
        atol: 1e-12,
    });
    ig.init(sys, 0.0, x0);
    let mut out = vec![(0.0, x0)];
    let mut next = dt;
    while ig.t() < t_end {
        ig.step(sys, t_end)?;
        while next <= ig.t() {
            out.push((next, ig.interpolate(next)));
            next += dt;
        }
    }
    Ok(out)
}

/// Fig. 2: the portraits for ε = 3 and 0.5 at δ = 1.
pub fn oscillator_portraits() -> Result<Vec<OscillatorPortrait>, FigureDataError> {
    let delta = 1.0;
    let starts = [(0.3, 0.0), (0.0, 2.6), (1.9, 0.0)];
    let mut portraits = Vec::new();
    for eps in [3.0, 0.5] {
        let osc = QuarticOscillator::new(eps, delta)?;
        let mut trajectories = Vec::new();
        for &(x, v) in &starts {
            let tr = trajectory(&osc, Vector::<2>::new(x, v), 40.0 + 60.0 / eps, 0.01)?;
            trajectories.push(PhaseTrajectory {
                start: (x, v),
                points: tr.iter().map(|(_, s)| (s[0], s[1])).collect(),
            });
        }
        portraits.push(OscillatorPortrait {
            epsilon: eps,
            delta,
            trajectories,
            inner_radius: corollary1_inner_radius(delta),
            outer_strip: corollary1_outer_strip(delta),
            linearized_amplitude: (eps < 1.0).then(|| linearized_amplitude(0.0, delta)),
        });
    }
    Ok(portraits)
}

/// Fig. 3: the limit cycles for ε = 0.5 and 3 at δ = 0.5.
pub fn accelerated_limit_cycles() -> Result<Vec<AcceleratedPortrait>, FigureDataError> {
    let delta = 0.5;
    let mut portraits = Vec::new();
    for eps in [0.5, 3.0] {
        let mut cycles = Vec::new();
        for alpha in [0.0, 0.15, 0.3] {
            let osc = QuarticOscillator::accelerated(eps, delta, alpha)?;
            let tr = trajectory(&osc, Vector::<2>::new(alpha + 0.05, 0.0), 120.0, 0.01)?;
            let cycle = tr
                .iter()
                .filter(|(t, _)| *t > 120.0 - 4.0 * PI)
                .map(|(_, s)| (s[0], s[1]))
                .collect();
            cycles.push(AcceleratedCycle {
                alpha,
                cycle,
                linearized_amplitude: linearized_amplitude(alpha, delta),
            });
        }
        portraits.push(AcceleratedPortrait {
            epsilon: eps,
            delta,
            cycles,
        });
    }
    Ok(portraits)
}
