//! What one step of a spring-mass apex return map yields, and the errors of the SLIP analysis:
//! the vocabulary that the numerical map, the approximate map and the runs share.

use crate::integrate::IntegrateError;
use crate::model::slip::SlipParams;
use crate::model::{ModelError, check};

/// Errors of the SLIP analysis (bad input or a failed computation), never a step failure.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SlipError {
    /// A parameter or initial value is out of range.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The stance integration failed.
    #[error(transparent)]
    Integrate(#[from] IntegrateError),
    /// The stance neither lifted off nor fell.
    #[error("the stance did not end within {duration} s (no liftoff and no fall)")]
    NoLiftoff {
        /// How long the stance was followed (s).
        duration: f64,
    },
    /// The a = 0 relations need Ẽs ≥ Ẽs_min(α0), eq. (32).
    #[error(
        "no a = 0 fixed point: dimensionless energy Ẽs = {energy} is below Ẽs_min(α0) = {minimum} (eq. 32)"
    )]
    BelowMinimumEnergy {
        /// The given Ẽs.
        energy: f64,
        /// Ẽs_min(α0).
        minimum: f64,
    },
    /// An edge search was not given a stable start, or found no unstable value up to its end.
    #[error(
        "no stability edge bracketed: {inside} is {}, and up to {outside} {}",
        if *.inside_stable { "stable" } else { "not stable" },
        if *.outside_stable { "everything is stable" } else { "a value is not stable" }
    )]
    NotBracketed {
        /// The end meant to be stable.
        inside: f64,
        /// Whether it is.
        inside_stable: bool,
        /// Where the search stopped.
        outside: f64,
        /// Whether every value up to there was stable.
        outside_stable: bool,
    },
    /// The fixed-point search failed.
    #[error("no fixed point of the apex map found near y = {guess} m ({reason})")]
    NoFixedPoint {
        /// Start of the search (m).
        guess: f64,
        /// Why it stopped.
        reason: &'static str,
    },
}

/// Why a step did not reach the next apex.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum StepFailure {
    /// The apex is below the touchdown height ℓ0·sin α0: the leg would be in the ground.
    NoTouchdown {
        /// Apex height (m).
        apex_height: f64,
        /// ℓ0·sin α0 (m).
        touchdown_height: f64,
    },
    /// The apex is above E_s/(m·g): no forward speed is left (eq. 27 has no real root).
    NotEnoughEnergy {
        /// Apex height (m).
        apex_height: f64,
        /// E_s/(m·g) (m).
        max_height: f64,
    },
    /// The centre of mass reached the ground in stance.
    Fell,
    /// Negative horizontal take-off velocity (running backwards, Fig. 5 (i)).
    Backward {
        /// ẋ_TO (m/s).
        speed: f64,
    },
    /// Negative vertical take-off velocity (Fig. 5 (i)).
    Descending {
        /// ẏ_TO (m/s).
        vertical_speed: f64,
    },
}

impl std::fmt::Display for StepFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NoTouchdown {
                apex_height,
                touchdown_height,
            } => write!(
                f,
                "no touchdown: apex {apex_height:.4} m below the landing height {touchdown_height:.4} m"
            ),
            Self::NotEnoughEnergy {
                apex_height,
                max_height,
            } => write!(
                f,
                "apex {apex_height:.4} m above E_s/(m·g) = {max_height:.4} m"
            ),
            Self::Fell => write!(f, "fell: the centre of mass reached the ground"),
            Self::Backward { speed } => {
                write!(f, "backward take-off: ẋ_TO = {speed:.4} m/s")
            }
            Self::Descending { vertical_speed } => {
                write!(f, "descending take-off: ẏ_TO = {vertical_speed:.4} m/s")
            }
        }
    }
}

/// One application of an apex return map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepOutcome {
    /// The next apex height y_{i+1} (m).
    Apex(f64),
    /// The step failed.
    Failed(StepFailure),
}

/// An apex return map y_i ↦ y_{i+1} at a fixed system energy (§2.2).
pub trait ApexReturnMap {
    /// The model parameters.
    fn params(&self) -> &SlipParams;
    /// The system energy E_s (J).
    fn energy(&self) -> f64;
    /// One step from the apex height `y` (m).
    fn step(&self, y: f64) -> Result<StepOutcome, SlipError>;
}

/// The outcome of a take-off with velocity (ẋ_TO, ẏ_TO) at height y_TO, eq. (25).
#[inline]
pub(crate) fn liftoff_outcome(p: &SlipParams, vx: f64, vy: f64, y: f64) -> StepOutcome {
    if vx < 0.0 {
        StepOutcome::Failed(StepFailure::Backward { speed: vx })
    } else if vy < 0.0 {
        StepOutcome::Failed(StepFailure::Descending { vertical_speed: vy })
    } else {
        StepOutcome::Apex(y + vy * vy / (2.0 * p.gravity))
    }
}

/// E_s = m/2·ẋ0² + m·g·y0 for a validated apex (y0 > 0, ẋ0 > 0, both finite).
pub fn apex_energy(params: &SlipParams, apex_height: f64, speed: f64) -> Result<f64, SlipError> {
    check(
        "apex_height",
        apex_height,
        apex_height > 0.0,
        "must be > 0 m",
    )?;
    check("speed", speed, speed > 0.0, "must be > 0 m/s")?;
    Ok(params.system_energy(apex_height, speed))
}
