//! The running-model parameterization of §V-A, eqs. (16)–(23): from gait numbers (speed, mass,
//! leg length, contact time, duty factor) to the quartic running model's parameters.

use super::closed_form::amplitude_from_max_compression;
use super::running::RunningParams;
use super::{ModelError, check};

/// The gait to emulate (inputs of Table II).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitSpec {
    /// Desired forward speed v_d (m/s).
    pub speed: f64,
    /// Mass m (kg).
    pub mass: f64,
    /// Leg rest length ℓ0 (m).
    pub leg_length: f64,
    /// Contact time t_c (s).
    pub contact_time: f64,
    /// Duty factor DF = t_c / (2(t_c + t_f)), eq. (17).
    pub duty_factor: f64,
    /// Gravity g (m/s²).
    pub gravity: f64,
}

/// The derived quantities of Table II.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Design {
    /// Maximum force f_max (N), eq. (17).
    pub f_max: f64,
    /// Angle of attack α_o (deg), eq. (21).
    pub touchdown_angle_deg: f64,
    /// Vertical touchdown speed v_y(t_TD) (m/s), eq. (20).
    pub touchdown_vy: f64,
    /// VBLA parameter μ, eq. (22).
    pub vbla_mu: f64,
    /// Maximum leg compression Δℓ (m), eq. (19).
    pub max_compression: f64,
    /// Leg stiffness k_p (N/m), eq. (18).
    pub stiffness: f64,
    /// Stance frequency ω (rad/s), eq. (18).
    pub omega: f64,
    /// Acceleration bias α = g/ω² (m), eq. (11).
    pub alpha: f64,
    /// Amplitude parameter δ (m), eq. (23).
    pub amplitude: f64,
    /// Flight time t_f (s) implied by the duty factor, eq. (17).
    pub flight_time: f64,
}

impl GaitSpec {
    /// Applies eqs. (17)–(23).
    ///
    /// # Example
    ///
    /// The marathon gait of Table II, then the model that runs it at ε = 5 m⁻²:
    ///
    /// ```
    /// use quartic_gait::model::parameterization::GaitSpec;
    ///
    /// let spec = GaitSpec {
    ///     speed: 5.55,
    ///     mass: 55.17,
    ///     leg_length: 1.0,
    ///     contact_time: 0.170,
    ///     duty_factor: 0.25,
    ///     gravity: 9.81,
    /// };
    /// let d = spec.design()?;
    /// assert!((d.stiffness - 9824.0).abs() < 1.0); // k_p (N/m), eq. (18)
    /// assert!((d.amplitude - 0.1219).abs() < 1e-4); // δ (m), eq. (23)
    /// assert!((d.vbla_mu - 0.493).abs() < 1e-3); // μ, eq. (22)
    /// let p = d.running_params(&spec, 5.0)?;
    /// assert_eq!((p.stiffness, p.amplitude), (d.stiffness, d.amplitude));
    /// # Ok::<(), quartic_gait::model::ModelError>(())
    /// ```
    pub fn design(&self) -> Result<Design, ModelError> {
        let v = check("speed", self.speed, self.speed > 0.0, "v > 0")?;
        let m = check("mass", self.mass, self.mass > 0.0, "m > 0")?;
        let l0 = check(
            "leg_length",
            self.leg_length,
            self.leg_length > 0.0,
            "ℓ0 > 0",
        )?;
        let tc = check(
            "contact_time",
            self.contact_time,
            self.contact_time > 0.0,
            "t_c > 0",
        )?;
        let df = check(
            "duty_factor",
            self.duty_factor,
            self.duty_factor > 0.0 && self.duty_factor < 0.5,
            "0 < DF < 0.5 (a running gait has flight)",
        )?;
        let g = check("gravity", self.gravity, self.gravity > 0.0, "g > 0")?;
        let cos_a = v * tc / (2.0 * l0);
        check(
            "speed",
            v,
            cos_a < 1.0,
            "v·t_c / (2ℓ0) < 1 (the leg must sweep less than its length)",
        )?;
        let f_max = m * g * std::f64::consts::PI / (4.0 * df); // (17)
        let angle = cos_a.acos(); // (21)
        let tc_pi = tc / std::f64::consts::PI;
        let vy = g * tc / 2.0 - f_max * tc / (m * std::f64::consts::PI); // (20)
        let dl = l0 - l0 * angle.sin() + f_max / m * tc_pi * tc_pi - g / 8.0 * tc * tc; // (19)
        check(
            "contact_time",
            dl,
            dl > 0.0,
            "gives a positive maximum compression, eq. (19)",
        )?;
        let stiffness = f_max / dl; // (18)
        let omega = (stiffness / m).sqrt();
        let alpha = g / (omega * omega);
        let s = vy + v * angle.tan();
        let mu = s / (g + s); // (22)
        let amplitude = amplitude_from_max_compression(alpha, dl); // (23)
        check(
            "amplitude",
            amplitude,
            amplitude > alpha,
            "δ from eq. (23) must exceed α",
        )?;
        Ok(Design {
            f_max,
            touchdown_angle_deg: angle.to_degrees(),
            touchdown_vy: vy,
            vbla_mu: mu,
            max_compression: dl,
            stiffness,
            omega,
            alpha,
            amplitude,
            flight_time: tc / (2.0 * df) - tc,
        })
    }
}

impl Design {
    /// The running-model parameters of this design with energy regulation ε.
    pub fn running_params(
        &self,
        spec: &GaitSpec,
        energy_regulation: f64,
    ) -> Result<RunningParams, ModelError> {
        RunningParams::new(
            spec.mass,
            spec.leg_length,
            self.stiffness,
            energy_regulation,
            self.amplitude,
            self.vbla_mu,
            spec.gravity,
        )
    }
}
