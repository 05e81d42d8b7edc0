//! The node's command state, off the loop: what the loop should run (its [`Target`]), the
//! speed regulation asked for, and the handlers of `cmd_vel`, `cmd_amplitude` and parameter
//! changes. Speed controllers and limit cycles are computed by the worker ([`super::worker`]),
//! never here: a handler only checks, records and submits.

use std::sync::mpsc;
use std::sync::{Arc, Mutex};

use super::lock;
use super::log::Rejections;
use super::parameters::NodeConfig;
use crate::analysis::spatial::HeadingController;
use crate::model::running::RunningParams;
use crate::rt::handoff::SlotWriter;
use crate::rt::{Rejection, ResetPoint, Target, check_amplitude, check_speed};

/// Work for the worker thread (the latest submitted wins).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Job {
    /// Number of the submission; a result is applied only if no newer job was submitted.
    pub generation: u64,
    /// The model parameters.
    pub params: RunningParams,
    /// `Some(v)`: build a speed controller for v; `None`: the limit cycle of `params`.
    pub speed: Option<f64>,
    /// Whether a `cmd_vel` asked for it (a failure is then a rejected command).
    pub from_cmd_vel: bool,
    /// Whether to build a heading controller for the gait too (not with `planar`).
    pub steer: bool,
}

/// The non-RT command state: what the loop should run, and the writers of its slots.
pub(crate) struct Control {
    pub config: NodeConfig,
    pub target: Target,
    /// The speed regulation asked for (the latest accepted `cmd_vel`; `None` after a δ command);
    /// the loop runs it once the worker has built its controller.
    pub speed_request: Option<f64>,
    /// The yaw rate the latest accepted `cmd_vel` asked for (rad/s; the loop follows it
    /// clipped to the heading controller's limit).
    pub yaw_rate_request: f64,
    pub generation: u64,
    pub targets: SlotWriter<Target>,
    pub resets: SlotWriter<ResetPoint>,
    pub jobs: mpsc::Sender<Job>,
}

impl Control {
    /// Re-sends values the full slots kept back.
    pub fn flush(&mut self) {
        self.targets.flush();
        self.resets.flush();
    }

    /// Whether the loop runs under the speed controller.
    pub fn regulating(&self) -> bool {
        self.target.controller.is_some()
    }

    /// Writes the target to the loop's slot, with the configured feedback.
    pub fn send_target(&mut self) {
        self.target.feedback = self.config.feedback;
        self.targets.write(self.target);
    }

    /// A new target for the gait; the steering (the turn and its controller) stays.
    pub fn set_target(&mut self, target: Target) {
        let steering = self.target.steering;
        self.target = target;
        self.target.steering = steering;
    }

    /// A new heading controller (built by the worker): the requested yaw rate is clipped to its
    /// limit again. Returns the yaw rate the loop then follows and whether it was clipped.
    pub fn set_heading_controller(&mut self, controller: HeadingController) -> (f64, bool) {
        self.target.steering.controller = Some(controller);
        let r = self.clip_yaw_rate();
        self.send_target();
        r
    }

    /// The requested yaw rate within the controller's limit, into the target.
    fn clip_yaw_rate(&mut self) -> (f64, bool) {
        let w = self.yaw_rate_request;
        let max = self
            .target
            .steering
            .controller
            .map_or(f64::INFINITY, |c| c.max_yaw_rate().abs());
        let followed = w.clamp(-max, max);
        self.target.steering.yaw_rate = followed;
        (followed, followed != w)
    }

    pub fn submit(&mut self, params: RunningParams, speed: Option<f64>, from_cmd_vel: bool) {
        self.generation += 1;
        let _ = self.jobs.send(Job {
            generation: self.generation,
            params,
            speed,
            from_cmd_vel,
            steer: !self.config.planar,
        });
    }

    /// Applies a validated configuration change. A new δ turns speed regulation off; other new
    /// model parameters under regulation rebuild the controller for them (the current one runs
    /// until then).
    pub fn apply(&mut self, new: NodeConfig) {
        let feedback_changed = new.feedback != self.config.feedback;
        if new.model != self.config.model {
            if new.model.amplitude != self.config.model.amplitude {
                self.speed_request = None;
            }
            match self.speed_request {
                Some(v) => self.submit(new.model, Some(v), false),
                None => {
                    self.set_target(Target::fixed(new.model, self.target.commanded_speed));
                    self.config.feedback = new.feedback;
                    self.send_target();
                    self.submit(new.model, None, false);
                }
            }
        }
        self.config = new;
        if feedback_changed {
            self.send_target();
        }
    }

    /// An accepted `cmd_amplitude`: δ fixed from the next apex, speed regulation off (also when
    /// δ equals the configured one, and a controller still being built is discarded).
    fn command_amplitude(&mut self, params: RunningParams) {
        self.speed_request = None;
        self.set_target(Target::fixed(params, self.target.commanded_speed));
        self.send_target();
        self.submit(params, None, false);
        self.config.model = params;
    }

    /// An accepted `cmd_vel` turn: the side-slip at once, the yaw rate within the limit of the
    /// heading controller in force. Returns the followed yaw rate and whether it was clipped.
    fn request_turn(&mut self, yaw_rate: f64, side_slip: f64) -> (f64, bool) {
        self.yaw_rate_request = yaw_rate;
        let before = self.target.steering;
        self.target.steering.side_slip = side_slip;
        let r = self.clip_yaw_rate();
        let after = self.target.steering;
        if (after.yaw_rate, after.side_slip) != (before.yaw_rate, before.side_slip) {
            self.send_target();
        }
        r
    }

    /// An accepted `cmd_vel` speed: asks the worker for a controller.
    fn request_speed(&mut self, v: f64) {
        if self.speed_request == Some(v) {
            return;
        }
        self.speed_request = Some(v);
        self.submit(self.config.model, Some(v), true);
    }
}

/// Handles `cmd_vel` and `cmd_amplitude`: checks, counts and warns, then updates the target
/// (`cmd_vel` through the worker, which may still reject an unreachable speed).
pub(crate) struct Commands {
    pub control: Arc<Mutex<Control>>,
    pub rejections: Arc<Rejections>,
}

impl Commands {
    /// A `cmd_vel` (geometry_msgs/Twist) in the template's base frame: the speed
    /// ‖(`linear.x`, `linear.y`)‖ regulated by δ, the side-slip atan2(`linear.y`, `linear.x`),
    /// the yaw rate `angular.z` (clipped to the steering limit). `linear.z` and `angular.x/y`
    /// have no meaning for the template and are ignored.
    pub fn twist(&self, linear_x: f64, linear_y: f64, angular_z: f64) {
        let (limits, planar) = {
            let c = lock(&self.control);
            (c.config.limits, c.config.planar)
        };
        if let Some(bad) = [linear_x, linear_y, angular_z]
            .into_iter()
            .find(|v| !v.is_finite())
        {
            return self
                .rejections
                .reject("cmd_vel", &Rejection::NotFinite(bad).to_string());
        }
        if planar && (linear_y != 0.0 || angular_z != 0.0) {
            return self.rejections.reject(
                "cmd_vel",
                &format!(
                    "planar:=true keeps the template in its plane: linear.y and angular.z must be 0, got {linear_y} m/s and {angular_z} rad/s"
                ),
            );
        }
        if linear_x < 0.0 {
            return self.rejections.reject(
                "cmd_vel",
                &format!(
                    "{} (linear.x: the template runs forward of its base)",
                    Rejection::Negative(linear_x)
                ),
            );
        }
        let speed = linear_x.hypot(linear_y);
        let speed = match check_speed(speed, limits) {
            Ok(v) => v,
            Err(e) => return self.rejections.reject("cmd_vel", &e.to_string()),
        };
        let mut c = lock(&self.control);
        c.request_speed(speed);
        let (followed, clipped) = c.request_turn(angular_z, linear_y.atan2(linear_x));
        drop(c);
        if clipped {
            self.rejections.clip(
                "cmd_vel",
                &format!(
                    "angular.z = {angular_z} rad/s is beyond the steering limit at {speed} m/s (`quartic_gait steering-map`); following {followed:.4} rad/s"
                ),
            );
        }
    }

    /// A `cmd_amplitude.data`.
    pub fn amplitude(&self, delta: f64) {
        let result = {
            let mut c = lock(&self.control);
            let model = c.config.model;
            check_amplitude(delta, &model).map(|p| c.command_amplitude(p))
        };
        if let Err(e) = result {
            self.rejections.reject("cmd_amplitude", &e.to_string());
        }
    }
}
