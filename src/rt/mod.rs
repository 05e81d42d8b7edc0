//! The real-time loop and its hand-offs (no ROS here).
//!
//! The loop ticks at `rate_hz` on absolute deadlines t_k = k / rate_hz, on a thread of its own
//! ([`RtThread`]) or, at the default scheduling policy, on the publishing thread's wake-ups
//! with the loop thread as a watchdog ([`shared`]); each tick advances the simulator *exactly*
//! to t_k with the core's real-time mode (`RunningSim::advance_to`), so a sample is the exact
//! model state at its stamp whatever the wake-up delay, and each event carries its located
//! time. A late wake-up processes every tick it missed, each to its own t_k (counted as
//! overruns): no interval is skipped.
//!
//! A tick never allocates or calls DDS, and on its own thread takes no lock: commands arrive
//! through latest-value slots ([`handoff::latest_slot`]), samples and events leave through
//! bounded SPSC queues that count drops. Commands are checked before they are sent
//! ([`command`]) and take effect at the next apex (`schedule_params`). With speed regulation
//! on, the [`Target`] carries a `SpeedController` (built off the loop) and the loop sets δ from
//! it at every exact apex (`set_params_in_flight`: in flight the leg force is zero). A fall or
//! a model error emits a `Fall` event and restarts the model at the apex of the current limit
//! cycle ([`ResetPoint`]); the loop keeps running.
//!
//! With `feedback` on, the robot's measured centre-of-mass states arrive through another SPSC
//! queue; the loop finds the robot's apexes in them and regulates δ on those, or restarts the
//! template from them ([`feedback`]).
//!
//! [`RtCore`] holds all of this without a thread or a clock, so a test can drive it with any
//! sequence of wake-up times.

pub mod clock;
pub mod command;
mod core;
pub mod feedback;
pub mod handoff;
mod records;
pub mod shared;
mod stats;
mod thread;
pub mod wake;

pub use self::clock::{Clock, SimClock, SimClockFeed, SteadyClock};
pub use self::command::{
    Rejection, ResetPoint, SpeedLimits, Target, TurnCommand, check_amplitude, check_speed,
};
pub use self::core::{Capacities, MAX_CATCH_UP, RtCore, RtIo, rt_pair};
pub use self::feedback::{FeedbackMode, FeedbackSettings, MeasuredState};
pub use self::records::{EventRecord, Fault, ResyncCorrection, SteeringState, TickRecord};
pub use self::stats::RtStats;
pub use self::thread::{RtOptions, RtThread, apply_rt_options, leave_realtime, set_current_fifo};
