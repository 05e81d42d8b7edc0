//! The papers' figures drawn from the data [`crate::analysis::figure_data`] computes:
//! `quartic_gait plot KIND`. One file per figure, named as its data (panels, series, labels
//! and colours); here the kinds and what the figures share.

use super::{Panels, PlotError};
use crate::analysis::figure_data as data;
use crate::model::running::RunningParams;
use plotters::style::RGBColor;
use std::f64::consts::PI;

mod apex_convergence;
mod force;
mod hop;
mod phase_portraits;
mod slip_return_map;

/// The figures `quartic_gait plot` draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Phase portraits of eq. (2) for ε = 3 and 0.5 with the Corollary 1 bounds (Fig. 2).
    Oscillator,
    /// Limit cycles of eq. (3) with the eq. (9) amplitude (Fig. 3).
    Accelerated,
    /// Hop in place, eq. (12), with its linearization (Fig. 4).
    Hop,
    /// Apex speed and height vs stride from several initial states (Fig. 6, Table I model).
    ApexConvergence,
    /// Force–time and force–compression loops for several ε at the marathon gait (Fig. 8).
    Force,
    /// Geyer's approximate apex return map with its fixed points (Geyer et al. Fig. 4).
    SlipReturnMap,
}

impl Kind {
    /// Every kind, in the papers' order.
    pub const ALL: [Kind; 6] = [
        Kind::Oscillator,
        Kind::Accelerated,
        Kind::Hop,
        Kind::ApexConvergence,
        Kind::Force,
        Kind::SlipReturnMap,
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Oscillator => "oscillator",
            Kind::Accelerated => "accelerated",
            Kind::Hop => "hop",
            Kind::ApexConvergence => "apex-convergence",
            Kind::Force => "force",
            Kind::SlipReturnMap => "slip-return-map",
        }
    }

    /// What the figure shows (one line).
    pub fn description(self) -> &'static str {
        match self {
            Kind::Oscillator => {
                "phase portraits of eq. (2), ε = 3 and 0.5, Corollary 1 bounds (quartic Fig. 2)"
            }
            Kind::Accelerated => {
                "limit cycles of eq. (3), δ = 0.5, with the eq. (9) amplitude (quartic Fig. 3)"
            }
            Kind::Hop => {
                "hop in place, eq. (12), ω = 13.34 1/s, with its linearization (quartic Fig. 4)"
            }
            Kind::ApexConvergence => {
                "apex speed and height vs stride, Table I model (quartic Fig. 6)"
            }
            Kind::Force => {
                "leg force vs time and vs compression for several ε, marathon gait (quartic Fig. 8)"
            }
            Kind::SlipReturnMap => {
                "approximate SLIP apex return map and its fixed points (Geyer et al. Fig. 4)"
            }
        }
    }

    /// The comma-separated list of names (for error messages).
    pub fn names() -> String {
        Self::ALL.map(Kind::name).join(", ")
    }

    /// Computes the figure's data; `gait` replaces the default model of `apex-convergence`
    /// (Table I) and `force` (marathon, whose ε is swept).
    pub fn build(self, gait: Option<RunningParams>) -> Result<Panels, PlotError> {
        Ok(match self {
            Kind::Oscillator => {
                phase_portraits::oscillator(&data::oscillator_portraits().map_err(data_err)?)
            }
            Kind::Accelerated => {
                phase_portraits::accelerated(&data::accelerated_limit_cycles().map_err(data_err)?)
            }
            Kind::Hop => hop::draw(&data::hop_in_place_orbits().map_err(data_err)?),
            Kind::ApexConvergence => {
                let p = match gait {
                    Some(p) => p,
                    None => table1_params()?,
                };
                apex_convergence::draw(&data::apex_convergence(p).map_err(data_err)?)
            }
            Kind::Force => force::draw(
                &data::force_loops(gait.unwrap_or_else(RunningParams::marathon))
                    .map_err(data_err)?,
            ),
            Kind::SlipReturnMap => {
                slip_return_map::draw(&data::slip_return_map().map_err(data_err)?)
            }
        })
    }
}

impl std::str::FromStr for Kind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| format!("unknown plot kind `{s}`; the kinds are: {}", Self::names()))
    }
}

fn data_err(e: impl std::fmt::Display) -> PlotError {
    PlotError::Data(e.to_string())
}

/// The points of the ellipse with centre (cx, cy) and half-axes rx, ry.
pub(super) fn circle(cx: f64, cy: f64, rx: f64, ry: f64) -> Vec<(f64, f64)> {
    (0..=200)
        .map(|i| {
            let t = 2.0 * PI * i as f64 / 200.0;
            (cx + rx * t.cos(), cy + ry * t.sin())
        })
        .collect()
}

pub(super) const GREY: RGBColor = RGBColor(90, 90, 90);
pub(super) const BLACK: RGBColor = RGBColor(0, 0, 0);

/// Table I's model: m = 50 kg, ℓ0 = 1 m, μ = 0.5, δ = 0.1 m, ω = 6π 1/s, ε = 5 1/m².
pub fn table1_params() -> Result<RunningParams, PlotError> {
    data::table1_params().map_err(data_err)
}
