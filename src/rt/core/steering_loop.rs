//! The loop's steering: the commanded turn (yaw rate ψ̇ and side-slip β of `cmd_vel`) followed by
//! the stride-to-stride heading controller ([`HeadingController`]), which at each apex sets the
//! steering offset φ of the coming stance — on the template's own apex, or with live feedback on
//! the robot's measured apex, as the speed regulation does with δ.
//!
//! The controller's reference ψ_ref is a velocity direction (unwrapped). It starts at the
//! template's heading, advances at ψ̇ and moves by Δβ when the side-slip command changes; a new
//! controller (a new commanded speed) continues from the old one's reference. So a command of
//! zero holds the line the template is on: the heading is a neutral direction of the gait, and
//! without a reference a disturbance would leave it turned for good. Nothing here allocates.

use super::RtCore;
use crate::analysis::spatial::HeadingController;
use crate::model::running::spatial::LegPlacement;
use crate::rt::command::TurnCommand;
use crate::rt::feedback::MeasuredApex;
use crate::rt::records::SteeringState;
use crate::rt::stats::RtStats;
use crate::sim::{Phase, SpatialEvent, SpatialSample, wrap_angle};

/// The loop's steering state.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Steering {
    yaw_rate: f64,
    side_slip: f64,
    controller: Option<HeadingController>,
    /// Offset φ for the robot's coming stance, from its last measured apex.
    robot: Option<f64>,
    /// φ for the template's next stance from the robot's apex (taken at the template's apex).
    pending: Option<f64>,
    /// The published base heading, kept continuous across restarts of the model.
    published: f64,
    /// (δ(φ) − δ(0), h(φ) − h(0)) of the last steering: how the turning gait's amplitude and
    /// apex height differ from the straight gait's, for the speed regulator (m).
    turn: (f64, f64),
}

/// The angle equal to `a` modulo 2π nearest to `near`.
fn unwrap_near(near: f64, a: f64) -> f64 {
    near + wrap_angle(a - near)
}

impl RtCore {
    /// A new steering command from the target, from the loop's time on: the reference goes on
    /// from where it was, moved by the change of the side-slip.
    pub(super) fn command_steering(&mut self, command: TurnCommand) {
        let t = self.sim.t();
        let heading = self.sim.heading();
        let st = &mut self.steering;
        let slip = command.side_slip - st.side_slip;
        let old = st.controller;
        st.controller = command.controller.map(|mut c| {
            match &old {
                Some(o) => c.continue_from(o, t, slip),
                None => c.hold(heading + slip, t),
            }
            // A finite rate within the controller's limit (checked and clipped on the I/O side).
            let _ = c.command(command.yaw_rate, t);
            c
        });
        if st.controller.is_none() {
            st.robot = None;
            st.pending = None;
        }
        st.yaw_rate = command.yaw_rate;
        st.side_slip = command.side_slip;
    }

    /// After a restart of the model (a fault): the controller holds the heading the template
    /// restarts on.
    pub(super) fn restart_steering(&mut self) {
        let (t, heading) = (self.sim.t(), self.sim.heading());
        let st = &mut self.steering;
        if let Some(c) = &mut st.controller {
            c.hold(heading, t);
        }
        st.robot = None;
        st.pending = None;
    }

    /// φ for the stride from an apex at time t with velocity direction `heading`, and the
    /// turn's δ feed-forward with it; counted.
    fn steering_for(&mut self, t: f64, heading: f64) -> Option<f64> {
        let c = self.steering.controller.as_mut()?;
        let cmd = c.steering(heading, t);
        let turn = c.turn_offsets(cmd.steering);
        self.steering.turn = if turn.0.is_finite() && turn.1.is_finite() {
            turn
        } else {
            (0.0, 0.0)
        };
        RtStats::add(&self.stats.steered_strides, 1);
        if cmd.clipped {
            RtStats::add(&self.stats.steering_clipped, 1);
        }
        Some(cmd.steering)
    }

    /// The turn in progress, for the speed regulator: (what it adds to δ, what it adds to the
    /// apex height) (m; zeros without steering).
    pub(super) fn turn_offsets(&self) -> (f64, f64) {
        if self.steering.controller.is_some() {
            self.steering.turn
        } else {
            (0.0, 0.0)
        }
    }

    /// At a template apex: the steering offset of the coming stance, from the template's own
    /// heading, or with live feedback from the robot's last measured apex.
    pub(super) fn steer(&mut self, apex: &SpatialEvent) {
        let phi = if self.feedback.live {
            self.steering.pending.take()
        } else {
            let heading = self.sim.heading();
            self.steering_for(apex.t, heading)
        };
        if let Some(phi) = phi {
            self.set_steering(phi);
        }
    }

    /// At a measured apex with feedback on: φ for the robot's coming stance from its measured
    /// heading; in flight the template takes it at once, else at its next apex.
    pub(super) fn steer_robot(&mut self, apex: &MeasuredApex) {
        RtStats::set_f64(&self.stats.measured_apex_heading, apex.heading);
        let Some(phi) = self.steering_for(apex.t, apex.heading) else {
            return;
        };
        self.steering.robot = Some(phi);
        if self.sim.phase() == Phase::Flight {
            self.set_steering(phi);
        } else {
            self.steering.pending = Some(phi);
        }
    }

    fn set_steering(&mut self, phi: f64) {
        if self
            .sim
            .set_placement(LegPlacement::Vbla { steering: phi })
            .is_err()
        {
            // Too late in this flight (the foot would already be down): the stance keeps its φ.
            RtStats::add(&self.stats.refused_targets, 1);
        }
    }

    /// φ for the robot's coming stance: from its last measured apex while the feedback is live,
    /// else the template's own.
    pub(super) fn robot_steering(&self) -> f64 {
        match (self.feedback.live, self.steering.robot) {
            (true, Some(phi)) => phi,
            _ => self.sim.placement().steering(),
        }
    }

    /// The steering published with this tick's sample.
    pub(super) fn steering_state(&mut self, sample: &SpatialSample) -> SteeringState {
        let robot_steering = self.robot_steering();
        let st = &mut self.steering;
        let base = sample.heading - st.side_slip;
        if base.is_finite() {
            st.published = unwrap_near(st.published, base);
        }
        let reference = st.controller.map_or(f64::NAN, |c| c.reference(sample.t).0);
        SteeringState {
            yaw_rate: st.yaw_rate,
            side_slip: st.side_slip,
            heading: st.published,
            robot_steering,
            reference,
        }
    }
}
