//! Faults in the loop: a fall or a model error emits a `Fall` event and restarts the model at
//! the apex of the current limit cycle (or the start one), where the template was and along its
//! heading, so the loop keeps running.

use super::{RtCore, push_event};
use crate::integrate::Tolerance;
use crate::math::Vec3;
use crate::model::running::spatial::LegPlacement;
use crate::rt::records::{EventRecord, Fault};
use crate::rt::stats::RtStats;
use crate::sim::{EventKind, SpatialEvent, SpatialSim};

impl RtCore {
    /// Advances the model to `t`, resetting it to the limit cycle after a fall or a model
    /// error (at most twice per tick: first to the latest reset point, then to the start one).
    pub(super) fn advance(&mut self, t: f64) {
        for attempt in 0..3 {
            self.buf.clear();
            let result = self.advance_sim(t);
            let mut fault = result.as_ref().err().map(Fault::of);
            let mut fall_at = None;
            for e in self.buf.iter() {
                if e.kind == EventKind::Fall {
                    fault = Some(Fault::Fell);
                    fall_at = Some(*e);
                }
            }
            self.forward_events();
            let Some(fault) = fault else {
                return;
            };
            // The state at the fault: the Fall event, or where the simulator stopped.
            let at = match fall_at {
                Some(e) => e,
                None => {
                    let s = self.sim.sample();
                    SpatialEvent {
                        kind: EventKind::Fall,
                        t: s.t,
                        x: s.x,
                        foot: s.foot,
                        stride: s.stride,
                        steering: s.steering,
                        touchdown_angle: 0.0,
                    }
                }
            };
            self.emit_fall(at, fault);
            RtStats::add(&self.stats.faults, 1);
            let point = if attempt == 0 {
                self.reset
            } else {
                self.fallback
            };
            let t0 = if at.t.is_finite() { at.t.min(t) } else { t };
            let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
            let heading = self.sim.heading();
            let (s, c) = if heading.is_finite() {
                heading.sin_cos()
            } else {
                (0.0, 1.0)
            };
            let position = Vec3::new(finite(at.x[0]), finite(at.x[1]), point.height);
            let velocity = Vec3::new(point.speed * c, point.speed * s, 0.0);
            match SpatialSim::at_apex(
                point.params,
                LegPlacement::VBLA,
                t0,
                position,
                velocity,
                Tolerance::DEFAULT,
            ) {
                Ok(sim) => {
                    self.stride_offset += self.sim.stride() + 1;
                    self.restart_steering();
                    self.sim = sim;
                    self.scheduled = point.params;
                }
                Err(_) => continue,
            }
        }
    }

    fn emit_fall(&mut self, mut at: SpatialEvent, fault: Fault) {
        at.kind = EventKind::Fall;
        let record = EventRecord {
            event: self.shifted(at),
            fault: Some(fault),
            resync: None,
        };
        push_event(&mut self.events, &self.stats, record);
    }
}
