//! Hop in place, eq. (12), for three amplitudes δ, with its linearization (quartic Fig. 4).

use super::FigureDataError;
use crate::integrate::Tolerance;
use crate::math::Vector;
use crate::model::closed_form::{has_flight, linearized_amplitude};
use crate::model::hop::HopInPlace;
use crate::sim::hop::HopSim;

/// The hop for one δ.
#[derive(Clone, Debug, PartialEq)]
pub struct HopOrbit {
    /// Amplitude δ (m).
    pub delta: f64,
    /// (compression x (m), rate ẋ (m/s)) over the last 2 s of 20 s, after every accepted step
    /// and event in 2 ms pieces (so that the single-step flights show as parabolas).
    pub points: Vec<(f64, f64)>,
    /// Whether the orbit has a flight phase.
    pub flight: bool,
    /// The linearization's amplitude A (m) around x = α.
    pub linearized_amplitude: f64,
}

/// The hops of Fig. 4 and their common parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct HopOrbits {
    /// ω (1/s).
    pub omega: f64,
    /// g (m/s²).
    pub gravity: f64,
    /// ε (1/m²).
    pub epsilon: f64,
    /// α = g/ω² (m).
    pub alpha: f64,
    /// One per δ = 0.06, 0.09, 0.1219 m.
    pub orbits: Vec<HopOrbit>,
}

/// Fig. 4: ω = 13.34 1/s, ε = 50 1/m², each hop started from rest at the linearization's
/// deepest point.
pub fn hop_in_place_orbits() -> Result<HopOrbits, FigureDataError> {
    let (omega, g, eps) = (13.34, 9.81, 50.0);
    let alpha = g / (omega * omega);
    let mut orbits = Vec::new();
    for delta in [0.06, 0.09, 0.1219] {
        let m = HopInPlace::new(omega, eps, delta, g)?;
        let a0 = linearized_amplitude(alpha, delta);
        let mut sim = HopSim::new(
            m,
            0.0,
            Vector::<2>::new(alpha + a0, 0.0),
            Tolerance::DEFAULT,
        );
        let mut points = Vec::new();
        let t_end = 20.0;
        sim.run_until(t_end - 2.0, |_, _, _| {})?;
        for k in 1..=1000 {
            sim.run_until(t_end - 2.0 + 2e-3 * k as f64, |_, x, _| {
                points.push((x[0], x[1]))
            })?;
        }
        orbits.push(HopOrbit {
            delta,
            points,
            flight: has_flight(alpha, delta),
            linearized_amplitude: a0,
        });
    }
    Ok(HopOrbits {
        omega,
        gravity: g,
        epsilon: eps,
        alpha,
        orbits,
    })
}
