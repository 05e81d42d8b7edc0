//! The loop's counters, shared with the I/O side: relaxed atomics the loop only increments or
//! overwrites (no lock), read by `/diagnostics` and the run's summary.

use std::sync::atomic::{AtomicU64, Ordering};

/// Counters shared with the I/O side (relaxed atomics; the loop only increments).
#[derive(Debug, Default)]
pub struct RtStats {
    /// Ticks processed.
    pub ticks: AtomicU64,
    /// Ticks processed by a wake-up later than the next tick's deadline (caught up).
    pub overruns: AtomicU64,
    /// Samples dropped because the sample queue was full.
    pub sample_drops: AtomicU64,
    /// Events dropped because the event queue or the per-tick buffer was full.
    pub event_drops: AtomicU64,
    /// Faults (falls and model errors), each followed by a reset.
    pub faults: AtomicU64,
    /// Parameter targets the model refused (should stay 0: the I/O side checks them first),
    /// including a regulated δ outside (α, ℓ0) (the stride then keeps its δ).
    pub refused_targets: AtomicU64,
    /// Apexes at which the speed controller set δ for the coming stride.
    pub regulated_strides: AtomicU64,
    /// Measured states taken by the loop.
    pub measured_samples: AtomicU64,
    /// Measured states refused by the loop (not later than the one before).
    pub measured_out_of_order: AtomicU64,
    /// Apexes found in the measured states.
    pub measured_apexes: AtomicU64,
    /// Speed of the last measured apex (m/s), as `f64::to_bits` (NaN before the first).
    pub measured_apex_speed: AtomicU64,
    /// Times the feedback went stale (no measured state for `STALE_AFTER`).
    pub feedback_stale: AtomicU64,
    /// 1 while the feedback is live (a mode is set and measured states are fresh), else 0.
    pub feedback_live: AtomicU64,
    /// Resyncs made.
    pub resyncs: AtomicU64,
    /// Size of the last resync's position correction (m), as `f64::to_bits`.
    pub resync_correction: AtomicU64,
    /// Apexes at which the heading law set the steering offset for the coming stance.
    pub steered_strides: AtomicU64,
    /// Of those, the ones whose offset was clipped to the steering map's limit φ_max.
    pub steering_clipped: AtomicU64,
    /// Heading of the last measured apex (rad, atan2(ẏ, ẋ)), as `f64::to_bits` (NaN before).
    pub measured_apex_heading: AtomicU64,
    /// Times the loop thread took the ticks over from a publishing thread that left them
    /// [`super::shared::GRACE_TICKS`] periods late ([`super::shared`]).
    pub watchdog_takeovers: AtomicU64,
}

impl RtStats {
    pub(super) fn new() -> Self {
        let s = Self::default();
        Self::set_f64(&s.measured_apex_speed, f64::NAN);
        Self::set_f64(&s.measured_apex_heading, f64::NAN);
        s
    }
    pub(super) fn add(counter: &AtomicU64, n: u64) {
        counter.fetch_add(n, Ordering::Relaxed);
    }
    pub(super) fn set_f64(slot: &AtomicU64, v: f64) {
        slot.store(v.to_bits(), Ordering::Relaxed);
    }
    /// Reads a counter.
    pub fn get(counter: &AtomicU64) -> u64 {
        counter.load(Ordering::Relaxed)
    }
    /// Reads a value stored as `f64::to_bits`.
    pub fn get_f64(slot: &AtomicU64) -> f64 {
        f64::from_bits(slot.load(Ordering::Relaxed))
    }
}
