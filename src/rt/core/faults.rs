//! Faults in the loop: a fall or a model error emits a `Fall` event and restarts the model at
//! the apex of the current limit cycle (or the start one), so the loop keeps running.

use super::{RtCore, push_event};
use crate::integrate::Tolerance;
use crate::rt::records::{EventRecord, Fault};
use crate::rt::stats::RtStats;
use crate::sim::{Event, EventKind, RunningSim};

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
                    Event {
                        kind: EventKind::Fall,
                        t: s.t,
                        x: s.x,
                        foot: s.foot,
                        stride: s.stride,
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
            match RunningSim::at_apex(
                point.params,
                t0,
                point.speed,
                point.height,
                Tolerance::DEFAULT,
            ) {
                Ok(sim) => {
                    self.x_offset += if at.x[0].is_finite() { at.x[0] } else { 0.0 };
                    self.stride_offset += self.sim.stride() + 1;
                    self.sim = sim;
                    self.scheduled = point.params;
                }
                Err(_) => continue,
            }
        }
    }

    fn emit_fall(&mut self, mut at: Event, fault: Fault) {
        at.kind = EventKind::Fall;
        let record = EventRecord {
            event: self.shifted(at),
            fault: Some(fault),
            resync: None,
        };
        push_event(&mut self.events, &self.stats, record);
    }
}
