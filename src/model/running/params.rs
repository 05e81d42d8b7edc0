//! Validated parameters of the quartic running model, eqs. (11), (13)–(15).

use crate::model::{ModelError, check};

/// Parameters of the quartic running model (immutable, like Pinocchio's `Model`).
///
/// Names are those of the parameter files; ω = √(k/m) and α = g/ω² follow from eq. (11).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct RunningParams {
    /// Mass m (kg).
    pub mass: f64,
    /// Leg rest length ℓ0 (m).
    pub leg_length: f64,
    /// Leg stiffness k = m·ω² (N/m).
    pub stiffness: f64,
    /// Energy regulation ε (1/m²; ε = 0: a conservative spring-mass model).
    pub energy_regulation: f64,
    /// Amplitude parameter δ (m), δ > α.
    pub amplitude: f64,
    /// VBLA tuning parameter μ ∈ [0, 1), eq. (13).
    pub vbla_mu: f64,
    /// Gravity g (m/s²).
    pub gravity: f64,
}

/// The parameter names of [`RunningParams`], as in the parameter files.
pub const PARAMETER_NAMES: [&str; 7] = [
    "mass",
    "leg_length",
    "stiffness",
    "energy_regulation",
    "amplitude",
    "vbla_mu",
    "gravity",
];

impl RunningParams {
    /// Validates every parameter: m, ℓ0, k, g > 0; ε ≥ 0; μ ∈ [0, 1); δ > α = g·m/k.
    pub fn new(
        mass: f64,
        leg_length: f64,
        stiffness: f64,
        energy_regulation: f64,
        amplitude: f64,
        vbla_mu: f64,
        gravity: f64,
    ) -> Result<Self, ModelError> {
        check("mass", mass, mass > 0.0, "must be > 0 kg")?;
        check("leg_length", leg_length, leg_length > 0.0, "must be > 0 m")?;
        check("stiffness", stiffness, stiffness > 0.0, "must be > 0 N/m")?;
        check(
            "energy_regulation",
            energy_regulation,
            energy_regulation >= 0.0,
            "must be ≥ 0 1/m²",
        )?;
        check(
            "vbla_mu",
            vbla_mu,
            (0.0..1.0).contains(&vbla_mu),
            "must be in [0, 1)",
        )?;
        check("gravity", gravity, gravity > 0.0, "must be > 0 m/s²")?;
        let alpha = gravity * mass / stiffness;
        check(
            "amplitude",
            amplitude,
            amplitude > alpha,
            "must exceed α = g·m/k, eq. (11) (raise amplitude or stiffness)",
        )?;
        check(
            "amplitude",
            amplitude,
            amplitude < leg_length,
            "must be below leg_length",
        )?;
        Ok(Self {
            mass,
            leg_length,
            stiffness,
            energy_regulation,
            amplitude,
            vbla_mu,
            gravity,
        })
    }

    /// The same parameters with a new amplitude δ, validated.
    pub fn with_amplitude(&self, amplitude: f64) -> Result<Self, ModelError> {
        let p = *self;
        Self::new(
            p.mass,
            p.leg_length,
            p.stiffness,
            p.energy_regulation,
            amplitude,
            p.vbla_mu,
            p.gravity,
        )
    }

    /// Re-validates a value changed field by field.
    pub fn validated(self) -> Result<Self, ModelError> {
        let p = self;
        Self::new(
            p.mass,
            p.leg_length,
            p.stiffness,
            p.energy_regulation,
            p.amplitude,
            p.vbla_mu,
            p.gravity,
        )
    }

    /// Stance frequency ω = √(k/m) (rad/s), eq. (11).
    pub fn omega(&self) -> f64 {
        (self.stiffness / self.mass).sqrt()
    }

    /// Acceleration bias α = g/ω² (m), eq. (11).
    pub fn alpha(&self) -> f64 {
        self.gravity * self.mass / self.stiffness
    }

    /// The marathon gait of Table II with ε = 5 m⁻² (the embedded default).
    pub fn marathon() -> Self {
        Self {
            mass: 55.17,
            leg_length: 1.0,
            stiffness: 9824.0,
            energy_regulation: 5.0,
            amplitude: 0.1219,
            vbla_mu: 0.493,
            gravity: 9.81,
        }
    }
}

impl Default for RunningParams {
    fn default() -> Self {
        Self::marathon()
    }
}
