//! The data of the papers' figures (`quartic_gait plot KIND`), computed here and drawn by
//! [`crate::plot`]: trajectories, limit cycles, apex sequences, force loops and return maps in
//! SI units, with the parameters they were computed for. Pure functions, no drawing.
//!
//! One file per figure: `phase_portraits` (quartic Figs. 2 and 3), `hop` (Fig. 4),
//! `apex_convergence` (Fig. 6), `force` (Fig. 8), `slip_return_map` (Geyer et al. Fig. 4).

mod apex_convergence;
mod force;
mod hop;
mod phase_portraits;
mod slip_return_map;

pub use apex_convergence::{ApexConvergence, ApexRun, apex_convergence, table1_params};
pub use force::{ForceLoop, ForceLoops, force_loops};
pub use hop::{HopOrbit, HopOrbits, hop_in_place_orbits};
pub use phase_portraits::{
    AcceleratedCycle, AcceleratedPortrait, OscillatorPortrait, PhaseTrajectory,
    accelerated_limit_cycles, oscillator_portraits,
};
pub use slip_return_map::{Cobweb, SlipReturnMap, slip_return_map};

use crate::analysis::AnalysisError;
use crate::analysis::slip::SlipError;
use crate::integrate::IntegrateError;
use crate::model::ModelError;
use crate::sim::SimError;

/// Why a figure's data could not be computed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum FigureDataError {
    /// A model parameter is out of range.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// An integration failed.
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
    /// A simulation failed.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// No limit cycle was found.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// The spring-mass analysis failed.
    #[error(transparent)]
    Slip(#[from] SlipError),
    /// The running model fell on its limit cycle (force loops).
    #[error("ε = {energy_regulation}: the model fell")]
    Fell {
        /// The energy regulation ε of the gait (1/m²).
        energy_regulation: f64,
    },
}
