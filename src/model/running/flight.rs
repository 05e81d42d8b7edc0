//! Flight: ballistic motion in closed form, VBLA leg placement, eq. (13), and the touchdown guard.

use super::RunningParams;
use super::spatial::vbla_orientation;
use crate::math::roots::brent;
use crate::math::{Vec2, Vec3, Vector};

/// The VBLA leg orientation, eq. (13): 𝒪 = (1 − μ)·ṗ − μ·g·ŷ, normalised.
///
/// The sagittal-plane case of the one law, [`vbla_orientation`], with no lateral velocity (the
/// zero lateral term leaves every rounding as it was in the plane).
#[inline]
pub fn vbla_direction(params: &RunningParams, vx: f64, vy: f64) -> Vec2 {
    let o = vbla_orientation(params, &Vec3::new(vx, 0.0, vy));
    let o = Vec2::new(o.x, o.z);
    o / o.norm()
}

/// The potential contact point in flight, p_χ = p + ℓ0·𝒪/‖𝒪‖ (§V).
#[inline]
pub fn vbla_foot_point(params: &RunningParams, x: &Vector<4>) -> Vec2 {
    let o = vbla_direction(params, x[1], x[3]);
    Vec2::new(x[0], x[2]) + o * params.leg_length
}

/// Touchdown guard value: height of the VBLA foot point above the floor (fires when it reaches
/// the floor while descending, ẏ < 0).
#[inline]
pub fn touchdown_guard(params: &RunningParams, x: &Vector<4>, floor: f64) -> f64 {
    vbla_foot_point(params, x).y - floor
}

/// Leg angle to the horizontal at touchdown, α_o = −atan2(𝒪_y, 𝒪_x) (rad; §V-A).
#[inline]
pub fn touchdown_angle(params: &RunningParams, vx: f64, vy: f64) -> f64 {
    let o = vbla_direction(params, vx, vy);
    (-o.y).atan2(o.x)
}

/// A ballistic arc from (t0, x0): m·p̈ = −m·g, eq. (14).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ballistic {
    /// Start time (s).
    pub t0: f64,
    /// State at t0.
    pub x0: Vector<4>,
    /// Gravity g (m/s²).
    pub gravity: f64,
}

/// Why a flight has no touchdown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FlightFailure {
    /// The VBLA foot point is at or below the floor when the descent begins.
    NoClearance {
        /// Time at which the descent begins (s).
        t: f64,
        /// Foot-point height above the floor then (m).
        foot_height: f64,
    },
    /// The guard could not be evaluated (non-finite state).
    NonFinite,
}

impl Ballistic {
    /// The state at time t.
    #[inline]
    pub fn state_at(&self, t: f64) -> Vector<4> {
        let tau = t - self.t0;
        let x = &self.x0;
        Vector::<4>::new(
            x[0] + x[1] * tau,
            x[1],
            x[2] + x[3] * tau - 0.5 * self.gravity * tau * tau,
            x[3] - self.gravity * tau,
        )
    }

    /// Apex time (ẏ = 0 from positive to non-positive), if the arc is still rising at t0.
    pub fn apex_time(&self) -> Option<f64> {
        (self.x0[3] > 0.0).then(|| self.t0 + self.x0[3] / self.gravity)
    }

    /// The touchdown time: the first time after the descent begins at which the VBLA foot point
    /// reaches the floor. Beyond the apex the foot height decreases strictly (the body falls and
    /// 𝒪 turns further down), so the root is unique and Brent's method finds it to machine
    /// precision.
    pub fn touchdown_time(&self, params: &RunningParams, floor: f64) -> Result<f64, FlightFailure> {
        let t_a = self.apex_time().unwrap_or(self.t0);
        let h = |t: f64| touchdown_guard(params, &self.state_at(t), floor);
        descent_root(h, t_a, self.gravity)
    }
}

/// The time the foot height `h` reaches zero after the descent begins at `t_a`, for a foot that
/// falls at least as fast as a body in free fall under `gravity` (so the root is unique and lies
/// within the free-fall time from h(t_a)); Brent's method to machine precision. Both the planar
/// and the spatial flight find their touchdown this way.
pub fn descent_root(h: impl Fn(f64) -> f64, t_a: f64, gravity: f64) -> Result<f64, FlightFailure> {
    let h_a = h(t_a);
    if !h_a.is_finite() {
        return Err(FlightFailure::NonFinite);
    }
    if h_a <= 0.0 {
        return Err(FlightFailure::NoClearance {
            t: t_a,
            foot_height: h_a,
        });
    }
    // Beyond t_a the foot falls at least as fast as the body: h(t) ≤ h_a − g(t − t_a)²/2.
    let t_b = t_a + (2.0 * h_a / gravity).sqrt() * (1.0 + 1e-9) + 1e-12;
    let root = brent(&h, t_a, t_b, h_a, h(t_b)).ok_or(FlightFailure::NonFinite)?;
    Ok(root.hi)
}
