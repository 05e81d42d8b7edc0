//! The two modes' loops, once for both running simulators: real time (advance exactly to a
//! target time, handing over every event on the way) and offline (run to the next apex). A
//! simulator only provides its single step, [`EventStepper::step_event`].

use super::{EventKind, EventSink, SimError};

/// Events allowed inside one real-time advance before it is a failure (a chattering contact).
pub(super) const MAX_EVENTS_PER_ADVANCE: usize = 64;
/// Events allowed before an apex offline: a stride has a handful; the bound only stops a
/// chattering contact.
const MAX_EVENTS_PER_STRIDE: usize = 1024;

/// A hybrid simulator stepped from event to event.
pub(super) trait EventStepper {
    /// Its located event.
    type Event: Copy;
    /// Its time now (s).
    fn now(&self) -> f64;
    /// Advances to the next event or to `t_limit`, whichever comes first (`Ok(None)`: at
    /// `t_limit`).
    fn step_event(&mut self, t_limit: f64) -> Result<Option<Self::Event>, SimError>;
    /// The kind and the time of an event.
    fn kind_and_time(event: &Self::Event) -> (EventKind, f64);
}

/// Real-time mode: advances exactly to `t_target`, pushing every event on the way with its
/// exact time; stops at a `Fall` event and returns `Ok` (the state is at the fall).
#[inline]
pub(super) fn advance_to<S: EventStepper>(
    sim: &mut S,
    t_target: f64,
    events: &mut impl EventSink<S::Event>,
) -> Result<(), SimError> {
    for _ in 0..MAX_EVENTS_PER_ADVANCE {
        if sim.now() >= t_target {
            return Ok(());
        }
        if let Some(e) = sim.step_event(t_target)? {
            events.push(e);
            if S::kind_and_time(&e).0 == EventKind::Fall {
                return Ok(());
            }
        }
    }
    if sim.now() >= t_target {
        Ok(())
    } else {
        Err(SimError::TooManyEvents { t: t_target })
    }
}

/// Offline mode: runs to the next apex, pushing the events on the way (a fall is an error).
pub(super) fn run_to_apex<S: EventStepper>(
    sim: &mut S,
    events: &mut impl EventSink<S::Event>,
) -> Result<(), SimError> {
    for _ in 0..MAX_EVENTS_PER_STRIDE {
        if let Some(e) = sim.step_event(f64::INFINITY)? {
            events.push(e);
            match S::kind_and_time(&e) {
                (EventKind::Apex, _) => return Ok(()),
                (EventKind::Fall, t) => return Err(SimError::Fallen { t }),
                _ => {}
            }
        }
    }
    Err(SimError::TooManyEvents { t: sim.now() })
}
