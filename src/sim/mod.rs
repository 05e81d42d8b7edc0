//! Simulators: the mutable hybrid state of a model (Drake's Context, Pinocchio's Data) and the
//! driver that advances it with an integrator, emitting exactly timed events.
//!
//! - [`RunningSim`], the running model's simulator (`running.rs`), with its event vocabulary
//!   (`events.rs`), its records and samples (`records.rs`), its errors (`error.rs`) and the
//!   stance integration with its run-time FMA dispatch (`stance_dispatch.rs`).
//! - [`hop::HopSim`], the hop-in-place model's simulator.

mod error;
mod events;
pub mod hop;
mod records;
mod running;
mod stance_dispatch;

pub use self::error::SimError;
pub use self::events::{Event, EventBuffer, EventKind, EventSink, Phase};
pub use self::records::{ApexState, Sample, StanceRecord};
pub use self::running::{RunningSim, StanceMonitors};
