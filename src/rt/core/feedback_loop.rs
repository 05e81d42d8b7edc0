//! The loop's half of the robot feedback ([`crate::rt::feedback`]): taking measured states at
//! each tick, acting on measured apexes, and restarting the template from one (resync).

use super::RtCore;
use crate::integrate::Tolerance;
use crate::math::Vec3;
use crate::model::running::spatial::LegPlacement;
use crate::rt::feedback::{Detection, FeedbackMode, MeasuredApex, STALE_AFTER, resync_deadline};
use crate::rt::records::{EventRecord, ResyncCorrection};
use crate::rt::stats::RtStats;
use crate::sim::{EventKind, Phase, SpatialEvent, SpatialSim};

impl RtCore {
    /// Takes the measured states up to loop time `t` (later ones wait for their tick), acts on
    /// the apexes among them, and decides whether the feedback is live.
    pub(super) fn take_measured(&mut self, t: f64) {
        while let Ok(s) = self.measured.peek() {
            if s.t > t {
                break;
            }
            let s = *s;
            let _ = self.measured.pop();
            RtStats::add(&self.stats.measured_samples, 1);
            match self.feedback.detector.push(s) {
                Detection::OutOfOrder => {
                    RtStats::add(&self.stats.measured_out_of_order, 1);
                    continue;
                }
                Detection::Apex(apex) => self.on_measured_apex(apex),
                Detection::Nothing => {}
            }
            self.feedback.last_sample = Some(s.t);
        }
        let fb = &mut self.feedback;
        let fresh = fb.last_sample.is_some_and(|ts| t - ts <= STALE_AFTER);
        let live = fb.settings.mode != FeedbackMode::None && fresh;
        if fb.live && !fresh {
            RtStats::add(&self.stats.feedback_stale, 1);
            fb.detector.reset();
        }
        if !live {
            fb.delta = None;
            fb.robot_delta = None;
            fb.resync = None;
        }
        if fb.settings.mode == FeedbackMode::None {
            fb.regulator.reset();
        }
        fb.live = live;
        self.stats
            .feedback_live
            .store(u64::from(live), std::sync::atomic::Ordering::Relaxed);
    }

    /// A measured apex: reported, and with feedback on, δ for the next template stride and
    /// (resync) a restart of the template from it.
    fn on_measured_apex(&mut self, apex: MeasuredApex) {
        RtStats::add(&self.stats.measured_apexes, 1);
        RtStats::set_f64(&self.stats.measured_apex_speed, apex.speed);
        let previous = self.robot_amplitude();
        let fb = &mut self.feedback;
        if fb.settings.mode == FeedbackMode::None {
            return;
        }
        self.steer_robot(&apex);
        // The regulator about the turning gait: its apex height and δ offsets.
        let (d_delta, d_height) = self.turn_offsets();
        let straight = MeasuredApex {
            height: apex.height - d_height,
            ..apex
        };
        let fb = &mut self.feedback;
        if let Some(ctl) = &self.controller {
            let d = fb
                .regulator
                .amplitude(ctl, &straight, &fb.settings, previous - d_delta)
                + d_delta;
            fb.delta = Some(d);
            fb.robot_delta = Some(d);
        }
        if fb.settings.mode == FeedbackMode::Speed && self.sim.phase() == Phase::Flight {
            // The template's coming stance is the robot's next one (the phases are close):
            // δ now, in flight, where it cannot make the leg force jump.
            if let Some(d) = self.feedback.delta.take()
                && self.set_stride_amplitude(d).is_err()
            {
                // The stride keeps its δ; counted like any δ the model refuses.
                RtStats::add(&self.stats.refused_targets, 1);
            }
            return;
        }
        let fb = &mut self.feedback;
        if fb.settings.mode == FeedbackMode::Resync {
            let touchdown = self.sim.stance().touchdown_state[2] - self.sim.floor();
            let deadline = resync_deadline(&apex, touchdown, self.sim.params().gravity);
            fb.resync = Some((apex, deadline));
        }
    }

    /// δ for the robot's coming stance: the one chosen at its last measured apex while the
    /// feedback is live and regulation on, else the template's own.
    pub(super) fn robot_amplitude(&self) -> f64 {
        match (
            self.feedback.live,
            self.feedback.robot_delta,
            &self.controller,
        ) {
            (true, Some(d), Some(_)) => d,
            _ => self.sim.params().amplitude,
        }
    }

    /// The resync to make now, if the template is in flight and the robot is still falling
    /// from its apex (else it waits for the template's liftoff, or lapses).
    pub(super) fn due_resync(&mut self, _t: f64) -> Option<MeasuredApex> {
        let (apex, deadline) = self.feedback.resync?;
        if self.sim.t() > deadline {
            self.feedback.resync = None;
            return None;
        }
        if self.sim.phase() != Phase::Flight {
            return None;
        }
        self.feedback.resync = None;
        Some(apex)
    }

    /// Restarts the template at the measured apex (its time, position, speed and height), with
    /// δ for this stride from the measured apex, and reports the correction.
    pub(super) fn resync(&mut self, apex: MeasuredApex) {
        if apex.t > self.sim.t() {
            // The template lags: bring it to the apex time; if that ends its flight, wait.
            self.advance(apex.t);
            if self.sim.phase() != Phase::Flight {
                let deadline = resync_deadline(
                    &apex,
                    self.sim.stance().touchdown_state[2] - self.sim.floor(),
                    self.sim.params().gravity,
                );
                self.feedback.resync = Some((apex, deadline));
                return;
            }
        }
        // Both states at the template's time, the robot's by its ballistic flight from the apex.
        let s = self.sim.sample();
        let g = self.sim.params().gravity;
        let dt = s.t - apex.t;
        let (vx, vy) = apex.velocity();
        let measured_p = Vec3::new(
            apex.x + vx * dt,
            apex.y + vy * dt,
            apex.height - 0.5 * g * dt * dt,
        );
        let measured_v = Vec3::new(vx, vy, -g * dt);
        let template_p = Vec3::new(s.x[0], s.x[1], s.x[2] - self.sim.floor());
        let template_v = Vec3::new(s.x[3], s.x[4], s.x[5]);
        let current = *self.sim.params();
        let regulated = self
            .feedback
            .delta
            .take()
            .and_then(|d| current.with_amplitude(d).ok());
        let params = regulated.unwrap_or(current);
        let placement = LegPlacement::Vbla {
            steering: self.robot_steering(),
        };
        let Ok(mut sim) = SpatialSim::at_apex(
            params,
            placement,
            apex.t,
            Vec3::new(apex.x, apex.y, apex.height),
            Vec3::new(vx, vy, 0.0),
            Tolerance::DEFAULT,
        ) else {
            RtStats::add(&self.stats.refused_targets, 1);
            return;
        };
        // Parameters waiting for the next apex (other than δ, which regulation sets) still wait.
        if self.scheduled.with_amplitude(params.amplitude).ok() != Some(params) {
            let _ = sim.schedule_params(self.scheduled);
        }
        if regulated.is_some() {
            RtStats::add(&self.stats.regulated_strides, 1);
        }
        self.stride_offset += self.sim.stride();
        self.sim = sim;
        let correction = ResyncCorrection {
            position: measured_p - template_p,
            velocity: measured_v - template_v,
        };
        RtStats::add(&self.stats.resyncs, 1);
        RtStats::set_f64(&self.stats.resync_correction, correction.position.norm());
        let start = self.sim.sample();
        let event = self.shifted(SpatialEvent {
            kind: EventKind::Apex,
            t: apex.t,
            x: start.x,
            foot: start.foot,
            stride: start.stride,
            steering: start.steering,
            touchdown_angle: 0.0,
        });
        let record = EventRecord {
            event,
            fault: None,
            resync: Some(correction),
        };
        super::push_event(&mut self.events, &self.stats, record);
    }
}
