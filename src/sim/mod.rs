//! Simulators: the mutable hybrid state of a model (Drake's Context, Pinocchio's Data) and the
//! driver that advances it with an integrator, emitting exactly timed events.
//!
//! - [`RunningSim`], the running model's simulator (`running.rs`), with its event vocabulary
//!   (`events.rs`), its records and samples (`records.rs`), its errors (`error.rs`) and the
//!   stance integration with its run-time FMA dispatch (`stance_dispatch.rs`).
//! - [`SpatialSim`], the same model in three dimensions, steered by its leg placement
//!   (`spatial.rs`), with its events, records and samples (`spatial_records.rs`).
//! - `driver.rs`: the real-time and offline loops, once for both running simulators.
//! - [`hop::HopSim`], the hop-in-place model's simulator.
//!
//! # Examples
//!
//! Offline, event to event ([`RunningSim::next_apex`]): three strides of the marathon gait
//! (Table III of the quartic paper) from an apex near its limit cycle:
//!
//! ```
//! use quartic_gait::integrate::Tolerance;
//! use quartic_gait::model::running::RunningParams;
//! use quartic_gait::sim::EventKind::{Apex, Liftoff, MaxCompression, PeakForce, Touchdown};
//! use quartic_gait::sim::{EventKind, RunningSim};
//!
//! let p = RunningParams::marathon();
//! let mut sim = RunningSim::at_apex(p, 0.0, 5.46, 0.92, Tolerance::DEFAULT)?;
//! let mut events = Vec::new();
//! for _ in 0..3 {
//!     sim.next_apex(&mut events)?;
//! }
//! // Each stride: touchdown, peak force, maximum compression, liftoff, apex.
//! let kinds: Vec<EventKind> = events[..5].iter().map(|e| e.kind).collect();
//! assert_eq!(kinds, [Touchdown, PeakForce, MaxCompression, Liftoff, Apex]);
//! assert_eq!((events.len(), sim.stride()), (15, 3));
//!
//! // Three periods T* ≈ 346 ms at ẋ* ≈ 5.46 m/s; t_c ≈ 176 ms, f_max ≈ 1725 N.
//! let apex = sim.apex_state();
//! assert!((apex.t - 1.03824).abs() < 1e-5);
//! assert!((apex.speed() - 5.45974).abs() < 1e-5);
//! assert!((sim.stance().contact_time() - 0.17608).abs() < 1e-5);
//! assert!((sim.stance().peak_force - 1724.6).abs() < 0.1);
//! # Ok::<(), quartic_gait::sim::SimError>(())
//! ```
//!
//! In real time ([`RunningSim::advance_to`]): one second of the marathon gait in ticks of 1 ms, as
//! the node runs it:
//!
//! ```
//! use quartic_gait::integrate::Tolerance;
//! use quartic_gait::model::running::RunningParams;
//! use quartic_gait::sim::{EventBuffer, EventKind, RunningSim};
//!
//! let p = RunningParams::marathon();
//! let mut sim = RunningSim::at_apex(p, 0.0, 5.46, 0.92, Tolerance::DEFAULT)?;
//! let mut events = EventBuffer::<16>::default();
//! let mut touchdowns = Vec::new();
//! for k in 1..=1000 {
//!     events.clear();
//!     sim.advance_to(f64::from(k) * 1e-3, &mut events)?;
//!     let td = events.iter().filter(|e| e.kind == EventKind::Touchdown);
//!     touchdowns.extend(td.map(|e| e.t));
//! }
//! assert_eq!(sim.t(), 1.0); // exactly on the last tick
//! // The events keep their exact times, between the ticks.
//! assert_eq!(touchdowns.len(), 3);
//! assert!((touchdowns[0] - 0.084667).abs() < 1e-6);
//! # Ok::<(), quartic_gait::sim::SimError>(())
//! ```

mod driver;
mod error;
mod events;
pub mod hop;
mod records;
mod running;
mod spatial;
mod spatial_records;
mod stance_dispatch;

pub use self::error::SimError;
pub use self::events::{Event, EventBuffer, EventKind, EventSink, Phase};
pub use self::records::{ApexState, Sample, StanceRecord};
pub use self::running::{RunningSim, StanceMonitors};
pub use self::spatial::SpatialSim;
pub use self::spatial_records::{
    SpatialApex, SpatialEvent, SpatialSample, SpatialStanceRecord, wrap_angle,
};
