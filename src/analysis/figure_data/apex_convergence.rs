//! Apex speed and height vs stride from several initial states (quartic Fig. 6).

use super::FigureDataError;
use crate::analysis::{ApexMap, fixed_point};
use crate::model::ModelError;
use crate::model::running::RunningParams;
use std::f64::consts::PI;

/// Table I's model: m = 50 kg, ℓ0 = 1 m, μ = 0.5, δ = 0.1 m, ω = 6π 1/s, ε = 5 1/m².
pub fn table1_params() -> Result<RunningParams, ModelError> {
    let w = 6.0 * PI;
    RunningParams::new(50.0, 1.0, 50.0 * w * w, 5.0, 0.1, 0.5, 9.81)
}

/// The apexes of one run of the apex map.
#[derive(Clone, Debug, PartialEq)]
pub struct ApexRun {
    /// The first apex (forward speed (m/s), height (m)).
    pub start: (f64, f64),
    /// (speed, height) of apex k = 0, 1, …: the start, then each stride's apex until the last
    /// stride or the first that fails.
    pub apexes: Vec<(f64, f64)>,
}

/// Runs of the apex map towards its fixed point.
#[derive(Clone, Debug, PartialEq)]
pub struct ApexConvergence {
    /// The model.
    pub params: RunningParams,
    /// The fixed point (speed ẋ* (m/s), apex height h* (m)).
    pub fixed_point: (f64, f64),
    /// Strides run from each start.
    pub strides: usize,
    /// Five runs from starts around the fixed point.
    pub runs: Vec<ApexRun>,
}

/// Fig. 6 for the model `p`: 150 strides from five starts around its fixed point.
pub fn apex_convergence(p: RunningParams) -> Result<ApexConvergence, FigureDataError> {
    let lc = fixed_point(p, None)?;
    let (vs, hs) = (lc.fixed_point[1], lc.apex_height);
    let map = ApexMap::new(p);
    let starts = [
        (vs - 0.8, hs + 0.10),
        (vs - 0.4, hs - 0.06),
        (vs + 0.5, hs + 0.05),
        (vs + 1.0, hs - 0.05),
        (vs + 0.2, hs + 0.20),
    ];
    let strides = 150;
    let mut runs = Vec::new();
    for &(v0, h0) in &starts {
        let (mut v, mut h) = (v0, h0);
        let mut apexes = vec![(v, h)];
        for _ in 1..=strides {
            match map.next_apex(v, h) {
                Ok(a) => {
                    (v, h) = (a.speed(), a.height());
                    apexes.push((v, h));
                }
                Err(_) => break,
            }
        }
        runs.push(ApexRun {
            start: (v0, h0),
            apexes,
        });
    }
    Ok(ApexConvergence {
        params: p,
        fixed_point: (vs, hs),
        strides,
        runs,
    })
}
