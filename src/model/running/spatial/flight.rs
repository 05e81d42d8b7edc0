//! Flight in three dimensions: the ballistic arc in closed form and its touchdown, where the
//! foot point of the leg placement reaches the floor while descending.

use super::placement::LegPlacement;
use super::stance::velocity;
use crate::math::{Vec3, Vector};
use crate::model::running::{FlightFailure, RunningParams, descent_root};

/// A ballistic arc from (t0, x0) in space: m·p̈ = −m·g·ẑ, eq. (14).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ballistic3 {
    /// Start time (s).
    pub t0: f64,
    /// State (x, y, z, ẋ, ẏ, ż) at t0.
    pub x0: Vector<6>,
    /// Gravity g (m/s²).
    pub gravity: f64,
}

impl Ballistic3 {
    /// The state at time t.
    #[inline]
    pub fn state_at(&self, t: f64) -> Vector<6> {
        let tau = t - self.t0;
        let x = &self.x0;
        Vector::<6>::new(
            x[0] + x[3] * tau,
            x[1] + x[4] * tau,
            x[2] + x[5] * tau - 0.5 * self.gravity * tau * tau,
            x[3],
            x[4],
            x[5] - self.gravity * tau,
        )
    }

    /// Apex time (ż = 0 from positive to non-positive), if the arc is still rising at t0.
    pub fn apex_time(&self) -> Option<f64> {
        (self.x0[5] > 0.0).then(|| self.t0 + self.x0[5] / self.gravity)
    }

    /// The foot point p + ℓ0·d̂ of `placement` at time t.
    #[inline]
    pub fn foot_point(&self, params: &RunningParams, placement: &LegPlacement, t: f64) -> Vec3 {
        let x = self.state_at(t);
        foot_point(params, placement, &x)
    }

    /// The touchdown time: the first time after the descent begins at which the foot point
    /// reaches the floor. Beyond the apex its height falls strictly: the body falls, and the leg
    /// turns further down (VBLA: 𝒪_z falls with ż while the horizontal velocity is constant; a
    /// steering rotation about ẑ leaves 𝒪_z alone) or keeps its angle (fixed placement). So the
    /// root is unique and Brent's method finds it to machine precision, as in the plane.
    pub fn touchdown_time(
        &self,
        params: &RunningParams,
        placement: &LegPlacement,
        floor: f64,
    ) -> Result<f64, FlightFailure> {
        let t_a = self.apex_time().unwrap_or(self.t0);
        let h = |t: f64| self.foot_point(params, placement, t).z - floor;
        descent_root(h, t_a, self.gravity)
    }
}

/// The foot point p + ℓ0·d̂ of `placement` for the state `x`.
#[inline]
pub fn foot_point(params: &RunningParams, placement: &LegPlacement, x: &Vector<6>) -> Vec3 {
    let p = Vec3::new(x[0], x[1], x[2]);
    p + placement.direction(params, &velocity(x)) * params.leg_length
}
