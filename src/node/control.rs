//! The node's command state, off the loop: what the loop should run (its [`Target`]), the
//! speed regulation asked for, and the handlers of `cmd_vel`, `cmd_amplitude` and parameter
//! changes. Speed controllers and limit cycles are computed by the worker ([`super::worker`]),
//! never here: a handler only checks, records and submits.

use std::sync::mpsc;
use std::sync::{Arc, Mutex};

use super::lock;
use super::log::Rejections;
use super::parameters::NodeConfig;
use crate::model::running::RunningParams;
use crate::rt::handoff::SlotWriter;
use crate::rt::{ResetPoint, Target, check_amplitude, check_speed};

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
}

/// The non-RT command state: what the loop should run, and the writers of its slots.
pub(crate) struct Control {
    pub config: NodeConfig,
    pub target: Target,
    /// The speed regulation asked for (the latest accepted `cmd_vel`; `None` after a δ command);
    /// the loop runs it once the worker has built its controller.
    pub speed_request: Option<f64>,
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

    fn submit(&mut self, params: RunningParams, speed: Option<f64>, from_cmd_vel: bool) {
        self.generation += 1;
        let _ = self.jobs.send(Job {
            generation: self.generation,
            params,
            speed,
            from_cmd_vel,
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
                    self.target = Target::fixed(new.model, self.target.commanded_speed);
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
        self.target = Target::fixed(params, self.target.commanded_speed);
        self.send_target();
        self.submit(params, None, false);
        self.config.model = params;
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
    /// A `cmd_vel.linear.x`.
    pub fn speed(&self, v: f64) {
        let limits = lock(&self.control).config.limits;
        match check_speed(v, limits) {
            Ok(v) => lock(&self.control).request_speed(v),
            Err(e) => self.rejections.reject("cmd_vel", &e.to_string()),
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
