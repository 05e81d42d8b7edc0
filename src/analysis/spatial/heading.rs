//! A stride-to-stride heading controller for the 3-D template, built off the real-time loop as
//! [`SpeedController`](crate::analysis::regulation::SpeedController) is: at each apex it chooses
//! the steering offset φ of the coming stance so that the heading ψ follows a reference ψ_ref
//! that advances at the commanded yaw rate ψ̇_c, and holds it when ψ̇_c = 0.
//!
//! The law. Under VBLA the heading is neutral (Floquet multiplier exactly 1, [`super::floquet`])
//! and a stride's heading change depends on its own φ and on the sagittal apex state alone,
//! never on ψ (rotation symmetry). So ψ_{k+1} = ψ_k + Δψ(φ_k), with Δψ(φ) the steering map of the
//! steady turning gaits at the commanded speed ([`super::steering`]), and the error at the next
//! apex is e_k + ψ̇_c·T(φ_k) − Δψ(φ_k), e_k = ψ_ref(t_k) − ψ_k. The controller solves
//!
//! Δψ(φ) − ψ̇_c·T(φ) = g·e_k
//!
//! for φ on the tabulated map (T(φ) is the turning gait's period: it shortens towards the
//! limit, so it is solved for, not taken from the straight gait). With g = 1 this would be
//! deadbeat on the heading; the default g = 0.7 ([`DEFAULT_GAIN`]) leaves 0.3 of the error per
//! stride, because near the limit of the stable turns the deadbeat's stride-to-stride φ
//! corrections couple with the sagittal period-2 mode (a multiplier near −1) and diverge. The
//! reference's rate ramps to a new command at 0.5 rad/s² and φ changes by at most 0.1 rad per
//! stride, so that a turn is entered through nearby steady turns; the ramp is slow enough for
//! that step (reversing a 10 m circle at 5 m/s, φ ≈ ±0.23, takes 2 s, 0.07 rad per stride: a
//! ramp that outran the step would let the heading error grow while φ lags, and near the limit
//! φ has little margin left to take it back); φ is clipped to ± the steering
//! map's limit; every clip is reported and counted. The controller also returns the feed-forward
//! amplitude δ(φ) of the turning gait, which keeps the commanded speed in the turn.
//!
//! The tables are built once per commanded speed ([`HeadingController::new`], tens of ms); each
//! apex then costs a scan of the table: no allocation, usable from the node's worker thread.

use super::SteeringError;
use super::steering::{SteeringLimit, TurningGait, steering_curve};
use crate::model::running::RunningParams;
use crate::sim::wrap_angle;

/// Turning gaits tabulated on [0, φ_max] (mirrored to [−φ_max, 0]).
const TABLE_POINTS: usize = 17;
/// Rows of the mirrored table; a fixed size keeps the controller `Copy`, so the node's loop can
/// take it through its wait-free command slot and drop it without freeing memory.
const TABLE_LEN: usize = 2 * TABLE_POINTS - 1;

/// Default gain on the heading error: 0.3 of the error is left per stride. The deadbeat g = 1
/// feeds the heading error of each stride back into φ at once, and near the limit of the stable
/// turns (a sagittal multiplier near −1) that couples with the period-2 sagittal mode: the 10 m
/// circle at 5 m/s diverges under g = 1 and runs under 0.7 and 0.5 (tests/heading_control.rs).
pub const DEFAULT_GAIN: f64 = 0.7;

/// Default largest change of φ per stride (rad).
pub const DEFAULT_MAX_STEP: f64 = 0.1;
/// Default ramp of the reference's yaw rate towards a new command (rad/s²): slow enough that φ
/// follows it within [`DEFAULT_MAX_STEP`] per stride (module doc).
pub const DEFAULT_MAX_YAW_ACCELERATION: f64 = 0.5;

/// What the controller asks of the coming stance.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SteeringCommand {
    /// Steering offset φ (rad).
    pub steering: f64,
    /// Feed-forward amplitude δ of the turning gait at that φ and the commanded speed (m).
    pub amplitude: f64,
    /// The heading error ψ_ref − ψ at this apex (rad, wrapped to (−π, π]).
    pub heading_error: f64,
    /// Whether φ was clipped to the steering map's limit.
    pub clipped: bool,
}

/// One row of the steering table.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Row {
    steering: f64,
    heading_change: f64,
    period: f64,
    amplitude: f64,
    apex_height: f64,
}

impl Row {
    fn of(g: &TurningGait, sign: f64) -> Self {
        Self {
            steering: sign * g.steering,
            heading_change: sign * g.heading_change,
            period: g.period,
            amplitude: g.amplitude,
            apex_height: g.apex_height,
        }
    }

    fn lerp(&self, other: &Self, s: f64) -> Self {
        let l = |a: f64, b: f64| a + (b - a) * s;
        Self {
            steering: l(self.steering, other.steering),
            heading_change: l(self.heading_change, other.heading_change),
            period: l(self.period, other.period),
            amplitude: l(self.amplitude, other.amplitude),
            apex_height: l(self.apex_height, other.apex_height),
        }
    }
}

/// The stride-to-stride heading controller (module doc).
#[derive(Clone, Copy, Debug)]
pub struct HeadingController {
    /// φ ascending from −φ_max to φ_max.
    table: [Row; TABLE_LEN],
    limit: SteeringLimit,
    speed: f64,
    /// The commanded yaw rate ψ̇_c (rad/s).
    yaw_rate: f64,
    /// ψ_ref at `t_reference` (rad, unwrapped).
    reference: f64,
    /// dψ_ref/dt at `t_reference` (rad/s): it ramps towards ψ̇_c.
    reference_rate: f64,
    t_reference: f64,
    /// The ramp of dψ_ref/dt (rad/s²).
    max_yaw_acceleration: f64,
    gain: f64,
    /// Largest change of φ from one stride to the next (rad).
    max_step: f64,
    /// φ of the last stride (rad).
    last: f64,
    clipped: u64,
}

impl HeadingController {
    /// A controller for the commanded speed `speed` on the model `params`, the steering limited
    /// by the friction cone μ_f = `friction`, holding the heading `heading` from time `t`.
    pub fn new(
        params: &RunningParams,
        speed: f64,
        friction: f64,
        heading: f64,
        t: f64,
    ) -> Result<Self, SteeringError> {
        if !(heading.is_finite() && t.is_finite()) {
            return Err(SteeringError::InvalidHeading { heading, t });
        }
        let curve = steering_curve(params, speed, TABLE_POINTS, friction)?;
        let half = &curve.gaits;
        if half.len() != TABLE_POINTS {
            return Err(SteeringError::TooFewPoints(half.len()));
        }
        let mut table = [Row::default(); TABLE_LEN];
        for (i, g) in half.iter().enumerate() {
            table[TABLE_POINTS - 1 - i] = Row::of(g, -1.0);
            table[TABLE_POINTS - 1 + i] = Row::of(g, 1.0);
        }
        let limit = curve.limit;
        Ok(Self {
            table,
            limit,
            speed,
            yaw_rate: 0.0,
            reference: heading,
            reference_rate: 0.0,
            t_reference: t,
            max_yaw_acceleration: DEFAULT_MAX_YAW_ACCELERATION,
            gain: DEFAULT_GAIN,
            max_step: DEFAULT_MAX_STEP,
            last: 0.0,
            clipped: 0,
        })
    }

    /// Sets the largest change of φ per stride (rad, > 0) and the ramp of the reference's yaw rate
    /// (rad/s², > 0; infinite: a step).
    pub fn with_limits(
        mut self,
        max_step: f64,
        max_yaw_acceleration: f64,
    ) -> Result<Self, SteeringError> {
        if !(max_step > 0.0 && max_yaw_acceleration > 0.0) {
            return Err(SteeringError::InvalidLimits {
                max_step,
                max_yaw_acceleration,
            });
        }
        self.max_step = max_step;
        self.max_yaw_acceleration = max_yaw_acceleration;
        Ok(self)
    }

    /// Sets the gain g ∈ (0, 1] on the heading error (1: deadbeat).
    pub fn with_gain(mut self, gain: f64) -> Result<Self, SteeringError> {
        if !(gain > 0.0 && gain <= 1.0) {
            return Err(SteeringError::InvalidGain(gain));
        }
        self.gain = gain;
        Ok(self)
    }

    /// The commanded speed the tables were built for (m/s).
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// The steering map's limit at that speed.
    pub fn limit(&self) -> &SteeringLimit {
        &self.limit
    }

    /// The largest steady yaw rate at that speed (rad/s): commands beyond it cannot be followed.
    pub fn max_yaw_rate(&self) -> f64 {
        self.limit.gait.yaw_rate
    }

    /// The commanded yaw rate ψ̇_c (rad/s).
    pub fn yaw_rate(&self) -> f64 {
        self.yaw_rate
    }

    /// How many apexes had φ clipped to the limit.
    pub fn clipped_count(&self) -> u64 {
        self.clipped
    }

    /// The reference heading ψ_ref(t) (rad, unwrapped) and its rate dψ_ref/dt (rad/s), for
    /// t ≥ the last command: the rate ramps at the largest yaw acceleration to ψ̇_c, then stays.
    pub fn reference(&self, t: f64) -> (f64, f64) {
        let dt = t - self.t_reference;
        let gap = self.yaw_rate - self.reference_rate;
        let a = self.max_yaw_acceleration.copysign(gap);
        let ramp = (gap / a).max(0.0);
        if ramp == 0.0 {
            (self.reference + self.yaw_rate * dt, self.yaw_rate)
        } else if dt <= ramp {
            (
                self.reference + self.reference_rate * dt + 0.5 * a * dt * dt,
                self.reference_rate + a * dt,
            )
        } else {
            let at_end = self.reference + self.reference_rate * ramp + 0.5 * a * ramp * ramp;
            (at_end + self.yaw_rate * (dt - ramp), self.yaw_rate)
        }
    }

    /// A new yaw-rate command from time `t`: the reference continues from ψ_ref(t), its rate
    /// ramping to `yaw_rate` at the largest yaw acceleration.
    pub fn command(&mut self, yaw_rate: f64, t: f64) -> Result<(), SteeringError> {
        if !(yaw_rate.is_finite() && t.is_finite()) {
            return Err(SteeringError::InvalidYawRate(yaw_rate));
        }
        (self.reference, self.reference_rate) = self.reference(t);
        self.t_reference = t;
        self.yaw_rate = yaw_rate;
        Ok(())
    }

    /// Takes over the turn of `other` at time `t` (another speed's controller): its reference
    /// heading moved by `shift` (rad; a new side-slip), the reference's rate, the commanded yaw
    /// rate and the last offset, so that a new controller continues the turn without a jump.
    pub fn continue_from(&mut self, other: &Self, t: f64, shift: f64) {
        let (reference, rate) = other.reference(t);
        self.reference = reference + shift;
        self.reference_rate = rate;
        self.t_reference = t;
        self.yaw_rate = other.yaw_rate;
        self.last = other.last;
    }

    /// Holds (from time `t`) the heading `heading`, keeping the commanded yaw rate.
    pub fn hold(&mut self, heading: f64, t: f64) {
        (_, self.reference_rate) = self.reference(t);
        self.reference = heading;
        self.t_reference = t;
    }

    /// How the steady turning gait at offset φ (and the controller's speed) differs from the
    /// straight one: (δ(φ) − δ(0), h(φ) − h(0)), its amplitude and its apex height (m). A speed
    /// regulator linearized about the straight gait stays right in the turn if it is given the
    /// apex height less h(φ) − h(0) and its δ is raised by δ(φ) − δ(0).
    pub fn turn_offsets(&self, phi: f64) -> (f64, f64) {
        let (turn, straight) = (self.at(phi), self.at(0.0));
        (
            turn.amplitude - straight.amplitude,
            turn.apex_height - straight.apex_height,
        )
    }

    /// The table interpolated at φ (within the table's range).
    fn at(&self, phi: f64) -> Row {
        let n = self.table.len();
        let k = self
            .table
            .windows(2)
            .position(|w| w[1].steering >= phi)
            .unwrap_or(n - 2);
        let (a, b) = (self.table[k], self.table[k + 1]);
        a.lerp(
            &b,
            ((phi - a.steering) / (b.steering - a.steering)).clamp(0.0, 1.0),
        )
    }

    /// The steering for the stance after the apex at time `t` with heading `heading` (rad).
    pub fn steering(&mut self, heading: f64, t: f64) -> SteeringCommand {
        let (reference, rate) = self.reference(t);
        let error = wrap_angle(reference - heading);
        let target = self.gain * error;
        // g(φ) = Δψ(φ) − ψ̇_ref·T(φ) − target, increasing in φ over the table.
        let g = |r: &Row| r.heading_change - rate * r.period - target;
        let (first, last) = (self.table[0], self.table[self.table.len() - 1]);
        let (row, clipped) = if !error.is_finite() {
            (self.table[self.table.len() / 2], false)
        } else if g(&first) >= 0.0 {
            (first, g(&first) > 0.0)
        } else if g(&last) <= 0.0 {
            (last, g(&last) < 0.0)
        } else {
            let k = self
                .table
                .windows(2)
                .position(|w| g(&w[1]) > 0.0)
                .unwrap_or(self.table.len() - 2);
            let (a, b) = (self.table[k], self.table[k + 1]);
            let (ga, gb) = (g(&a), g(&b));
            (a.lerp(&b, ga / (ga - gb)), false)
        };
        let (row, clipped) = if (row.steering - self.last).abs() > self.max_step {
            let phi = self.last + self.max_step.copysign(row.steering - self.last);
            (self.at(phi), true)
        } else {
            (row, clipped)
        };
        self.last = row.steering;
        if clipped {
            self.clipped += 1;
        }
        SteeringCommand {
            steering: row.steering,
            amplitude: row.amplitude,
            heading_error: error,
            clipped,
        }
    }
}
