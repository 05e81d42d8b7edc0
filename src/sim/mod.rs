//! Simulators: the mutable hybrid state of a model (Drake's Context, Pinocchio's Data) and the
//! driver that advances it with an integrator, emitting exactly timed events.

pub mod hop;
pub mod running;

pub use running::{
    ApexState, Event, EventBuffer, EventKind, EventSink, Phase, RunningSim, Sample, SimError,
    StanceMonitors, StanceRecord,
};
