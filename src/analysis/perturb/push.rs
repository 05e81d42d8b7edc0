//! A push: an impulse applied at a [`PushPhase`] of the stride that starts at the current apex.

use super::experiment::PushPhase;
use crate::math::Vec2;
use crate::sim::{EventKind, RunningSim, SimError};

/// Applies the impulse at `phase` of the stride that starts at the current apex.
pub(super) fn push(sim: &mut RunningSim, impulse: Vec2, phase: PushPhase) -> Result<(), SimError> {
    let dv = impulse / sim.params().mass;
    let kind = match phase {
        PushPhase::Apex => return sim.push(dv),
        PushPhase::Touchdown => EventKind::Touchdown,
        PushPhase::Liftoff => EventKind::Liftoff,
        PushPhase::MidStance => {
            // Monitor events are reported after their step: find the time on a copy, then
            // integrate exactly to it.
            let mut probe = sim.clone();
            let t = loop {
                match probe.next_event(f64::INFINITY)? {
                    Some(ev) if ev.kind == EventKind::MaxCompression => break ev.t,
                    Some(ev) if ev.kind == EventKind::Fall => {
                        return Err(SimError::Fallen { t: ev.t });
                    }
                    Some(ev) if ev.kind == EventKind::Liftoff => {
                        return Err(crate::model::ModelError::InvalidState(
                            "the stance ended without a maximum compression",
                        )
                        .into());
                    }
                    _ => {}
                }
            };
            sim.advance_to(t, &mut ())?;
            return sim.push(dv);
        }
    };
    for _ in 0..64 {
        if let Some(ev) = sim.next_event(f64::INFINITY)? {
            if ev.kind == kind {
                return sim.push(dv);
            }
            if ev.kind == EventKind::Fall {
                return Err(SimError::Fallen { t: ev.t });
            }
        }
    }
    Err(SimError::TooManyEvents { t: sim.t() })
}
