//! Leg placement in flight in three dimensions: the VBLA law of eq. (13) as a vector law, with a
//! steering offset of the leg's azimuth, and a fixed leg placement for comparison.
//!
//! Eq. (13) places the leg along 𝒪 = (1 − μ)·ṗ − μ·g·ẑ. With no steering, 𝒪 lies in the vertical
//! plane through the velocity, so the stance force does too and every stride stays in that
//! plane: the heading is a neutral direction of the gait (Peuker, Maufroy & Seyfarth 2012 found
//! the same for velocity-referenced leg placement).
//!
//! Steering leans the leg out of that plane: 𝒪̂ is turned by the steering offset φ about the
//! horizontal direction of travel ĥ, so the leg keeps its sagittal VBLA angle (the stance's
//! timing and the flight stay those of the straight gait) and its foot lands beside the path,
//! ℓ0·sin α_o·sin φ to the side. The leg pushes the body away from the foot, so a foot right of
//! the path turns the body left: φ is signed by the turn it makes (φ > 0, the foot right of the
//! path, turns left). Wu & Geyer (2013) steer their 3-D spring–mass runner by the foot's lateral
//! placement in the same way. Turning the leg's azimuth about ẑ instead moves the foot only by
//! ℓ0·cos α_o·sin φ and tilts the leg's sagittal angle with it: on the MuJoCo monopod
//! (examples/anchor_mujoco/NOTES.md) that law needed three times the offset for the same turn and
//! left a 16 ms flight and an unstable apex map at 0.5 rad/s and 5 m/s, where the lean runs.

use crate::math::Vec3;
use crate::model::running::RunningParams;

/// 𝒪 of eq. (13), (1 − μ)·ṗ − μ·g·ẑ, not normalised: the one VBLA law, in space. The planar
/// model's [`vbla_direction`](super::super::vbla_direction) is its case ṗ_y = 0.
#[inline]
pub fn vbla_orientation(params: &RunningParams, v: &Vec3) -> Vec3 {
    let mu = params.vbla_mu;
    Vec3::new(
        (1.0 - mu) * v.x,
        (1.0 - mu) * v.y,
        (1.0 - mu) * v.z - mu * params.gravity,
    )
}

/// How the leg is placed in flight: the unit direction from the centre of mass towards the foot,
/// which fixes the foot point p + ℓ0·d̂ and so the touchdown.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LegPlacement {
    /// VBLA, eq. (13), with the leg leaned by `steering` φ about the horizontal direction of
    /// travel: φ > 0 (rad) puts the foot right of the path and turns the body left (a positive
    /// yaw, REP-103). See [`leaned`].
    Vbla {
        /// Steering offset φ (rad).
        steering: f64,
    },
    /// The leg at a fixed world azimuth and a fixed angle of attack, whatever the velocity: the
    /// fixed leg placement that Seipel & Holmes (2005) found laterally unstable.
    FixedAttack {
        /// Azimuth of the leg's horizontal projection in the world (rad, from x towards y).
        azimuth: f64,
        /// Angle of the leg below the horizontal (rad; the planar α_o of §V-A).
        angle: f64,
    },
}

impl Default for LegPlacement {
    fn default() -> Self {
        Self::Vbla { steering: 0.0 }
    }
}

impl LegPlacement {
    /// Pure VBLA (no steering).
    pub const VBLA: Self = Self::Vbla { steering: 0.0 };

    /// The unit leg direction d̂ from the centre of mass towards the foot, at velocity `v`.
    #[inline]
    pub fn direction(&self, params: &RunningParams, v: &Vec3) -> Vec3 {
        match *self {
            Self::Vbla { steering } => {
                let o = vbla_orientation(params, v);
                leaned(&(o / o.norm()), steering)
            }
            Self::FixedAttack { azimuth, angle } => {
                let (sa, ca) = azimuth.sin_cos();
                let (se, ce) = angle.sin_cos();
                Vec3::new(ce * ca, ce * sa, -se)
            }
        }
    }

    /// The steering offset φ (rad; 0 for a fixed placement).
    pub fn steering(&self) -> f64 {
        match *self {
            Self::Vbla { steering } => steering,
            Self::FixedAttack { .. } => 0.0,
        }
    }

    /// Whether every parameter is finite.
    pub fn is_finite(&self) -> bool {
        match *self {
            Self::Vbla { steering } => steering.is_finite(),
            Self::FixedAttack { azimuth, angle } => azimuth.is_finite() && angle.is_finite(),
        }
    }
}

/// A unit leg direction û in the vertical plane of travel, leaned by φ about the horizontal
/// direction of travel ĥ = û_h/‖û_h‖: with û = a·ĥ + u_z·ẑ and r̂ = ĥ × ẑ (right of the path),
/// d̂ = a·ĥ + u_z·cos φ·ẑ − u_z·sin φ·r̂, the rotation by −φ about ĥ. A leg with no horizontal
/// part (no travel) is not leaned.
#[inline]
pub fn leaned(u: &Vec3, steering: f64) -> Vec3 {
    let rho = u.x.hypot(u.y);
    if steering == 0.0 || rho == 0.0 {
        return *u;
    }
    let (s, c) = steering.sin_cos();
    let k = u.z * s / rho;
    Vec3::new(u.x - k * u.y, u.y + k * u.x, u.z * c)
}

/// The leg's angle below the horizontal for a leg direction d̂ (rad; §V-A's α_o in the plane).
#[inline]
pub fn angle_of_attack(direction: &Vec3) -> f64 {
    (-direction.z).atan2(direction.x.hypot(direction.y))
}

/// The heading ψ of a velocity: the azimuth of its horizontal part, atan2(ẏ, ẋ) (rad).
#[inline]
pub fn heading(v: &Vec3) -> f64 {
    v.y.atan2(v.x)
}
