//! Clocks for the loop: the steady (monotonic) clock, simulated time from `/clock`, or any
//! [`Clock`] a test injects.
//!
//! Time is integer nanoseconds since the clock's origin, so tick deadlines are exact.

use std::sync::Arc;
use std::sync::atomic::{AtomicI64, Ordering};

use rustix::time::{ClockId, Timespec};

/// Longest single wait, so the loop can notice a stop request (ns).
pub const MAX_WAIT_NS: i64 = 50_000_000;

/// A time source the loop sleeps on.
pub trait Clock: Send {
    /// Nanoseconds since the origin, or `None` if the clock has not started (no `/clock` yet).
    fn now_ns(&mut self) -> Option<i64>;
    /// Sleeps until `deadline_ns` or for at most [`MAX_WAIT_NS`], whichever is first, and
    /// returns [`Self::now_ns`]. It may return early; the loop checks the time again.
    fn wait_until(&mut self, deadline_ns: i64) -> Option<i64>;
    /// The monotonic time (`CLOCK_MONOTONIC`, ns) at which this clock reads `loop_ns`, if the
    /// clock is the monotonic one: another thread can then sleep to a deadline of the loop.
    fn monotonic_at(&self, loop_ns: i64) -> Option<i64> {
        let _ = loop_ns;
        None
    }
}

/// The monotonic clock, sleeping with `clock_nanosleep(TIMER_ABSTIME)` on absolute deadlines.
#[derive(Clone, Copy, Debug)]
pub struct SteadyClock {
    origin: i64,
}

/// `CLOCK_MONOTONIC` now (ns).
pub(crate) fn monotonic_ns() -> i64 {
    let ts = rustix::time::clock_gettime(ClockId::Monotonic);
    ts.tv_sec
        .saturating_mul(1_000_000_000)
        .saturating_add(ts.tv_nsec)
}

/// A `Timespec` of `ns` nanoseconds (a time or a duration; negative ones floor).
pub(crate) fn timespec(ns: i64) -> Timespec {
    Timespec {
        tv_sec: ns.div_euclid(1_000_000_000),
        tv_nsec: ns.rem_euclid(1_000_000_000),
    }
}

/// Sets the calling thread's timer slack to 1 ns, for a thread that sleeps to deadlines: a
/// normal thread's default of 50 µs would be added to every wake-up. A refusal leaves the
/// default (later wake-ups, nothing else).
pub fn precise_timer_slack() {
    let _ = rustix::thread::set_current_timer_slack(std::num::NonZeroU64::new(1));
}

/// Sleeps until `CLOCK_MONOTONIC` reads `ns` (`clock_nanosleep(TIMER_ABSTIME)`). EINTR only
/// shortens the sleep: callers look at the time or their condition again.
pub(crate) fn sleep_until_monotonic(ns: i64) {
    let _ = rustix::thread::clock_nanosleep_absolute(ClockId::Monotonic, &timespec(ns));
}

impl SteadyClock {
    /// A clock whose origin is now.
    pub fn start() -> Self {
        Self::resumed_at(0)
    }

    /// A clock that reads `now_ns` now: a loop parked at loop time `now_ns` resumes where it
    /// stopped instead of catching up the time it was parked.
    pub fn resumed_at(now_ns: i64) -> Self {
        Self {
            origin: monotonic_ns() - now_ns,
        }
    }
}

impl Default for SteadyClock {
    fn default() -> Self {
        Self::start()
    }
}

impl Clock for SteadyClock {
    fn now_ns(&mut self) -> Option<i64> {
        Some(monotonic_ns() - self.origin)
    }

    fn wait_until(&mut self, deadline_ns: i64) -> Option<i64> {
        let now = monotonic_ns() - self.origin;
        let target = self.origin + deadline_ns.min(now.saturating_add(MAX_WAIT_NS));
        sleep_until_monotonic(target);
        self.now_ns()
    }

    fn monotonic_at(&self, loop_ns: i64) -> Option<i64> {
        Some(self.origin.saturating_add(loop_ns))
    }
}

/// Simulated time: the latest `/clock` value, written by the I/O side into a shared atomic.
///
/// The origin is the first value received (shared with the feed, so the I/O side stamps with
/// the same origin). The loop thread parks while it waits and each new `/clock` value unparks
/// it, so in lock-step with a simulator a tick follows its clock message at once instead of at
/// the next poll.
#[derive(Debug)]
pub struct SimClock {
    shared: Arc<SimShared>,
    registered: bool,
}

#[derive(Debug)]
struct SimShared {
    latest: AtomicI64,
    origin: AtomicI64,
    /// The loop thread that waits on this clock (registered at its first wait, so the loop
    /// takes this lock once per start, never per tick).
    waiter: std::sync::Mutex<Option<std::thread::Thread>>,
}

/// The writer's handle of a [`SimClock`]: stores each received `/clock` time (ns).
#[derive(Clone, Debug)]
pub struct SimClockFeed(Arc<SimShared>);

const UNSET: i64 = i64::MIN;

impl SimClockFeed {
    /// Records a received simulated time [ns since the ROS epoch].
    pub fn set(&self, ns: i64) {
        let _ = self
            .0
            .origin
            .compare_exchange(UNSET, ns, Ordering::AcqRel, Ordering::Acquire);
        self.0.latest.store(ns, Ordering::Release);
        let waiter = self.0.waiter.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(t) = waiter.as_ref() {
            t.unpark();
        }
    }

    /// The latest simulated time received [ns since the ROS epoch], if any.
    pub fn latest_ns(&self) -> Option<i64> {
        let v = self.0.latest.load(Ordering::Acquire);
        (v != UNSET).then_some(v)
    }

    /// The first simulated time received, the loop's origin (ns), if any.
    pub fn origin_ns(&self) -> Option<i64> {
        let v = self.0.origin.load(Ordering::Acquire);
        (v != UNSET).then_some(v)
    }

    /// Moves the origin so that the latest simulated time is loop time `loop_ns` (a parked loop
    /// resumes where it stopped); before the first `/clock` the first value stays the origin.
    pub fn rebase(&self, loop_ns: i64) {
        if let Some(latest) = self.latest_ns() {
            self.0.origin.store(latest - loop_ns, Ordering::Release);
        }
    }

    /// A clock on this feed (for a loop thread started again).
    pub fn clock(&self) -> SimClock {
        SimClock {
            shared: self.0.clone(),
            registered: false,
        }
    }
}

impl SimClock {
    /// A simulated clock and the feed that the `/clock` subscriber writes.
    pub fn new() -> (Self, SimClockFeed) {
        let shared = Arc::new(SimShared {
            latest: AtomicI64::new(UNSET),
            origin: AtomicI64::new(UNSET),
            waiter: std::sync::Mutex::new(None),
        });
        (
            Self {
                shared: shared.clone(),
                registered: false,
            },
            SimClockFeed(shared),
        )
    }
}

impl Clock for SimClock {
    fn now_ns(&mut self) -> Option<i64> {
        let origin = self.shared.origin.load(Ordering::Acquire);
        let v = self.shared.latest.load(Ordering::Acquire);
        if origin == UNSET || v == UNSET {
            return None;
        }
        Some(v - origin)
    }

    fn wait_until(&mut self, deadline_ns: i64) -> Option<i64> {
        if !self.registered {
            let mut waiter = self.shared.waiter.lock().unwrap_or_else(|e| e.into_inner());
            *waiter = Some(std::thread::current());
            self.registered = true;
        }
        let start = std::time::Instant::now();
        let limit = std::time::Duration::from_nanos(MAX_WAIT_NS as u64);
        loop {
            if let Some(now) = self.now_ns()
                && now >= deadline_ns
            {
                return Some(now);
            }
            let waited = start.elapsed();
            if waited >= limit {
                return self.now_ns();
            }
            // An unpark that came before the park is kept, so no clock value is missed.
            std::thread::park_timeout(limit - waited);
        }
    }
}

/// The wall-clock (system) time now (ns since the Unix epoch), for stamping steady-clock runs.
pub fn system_time_ns() -> i64 {
    let ts = rustix::time::clock_gettime(ClockId::Realtime);
    ts.tv_sec
        .saturating_mul(1_000_000_000)
        .saturating_add(ts.tv_nsec)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steady_clock_waits_to_the_deadline() {
        let mut c = SteadyClock::start();
        let now = c.wait_until(2_000_000).unwrap_or(0);
        assert!(now >= 2_000_000, "{now}");
    }

    #[test]
    fn sim_clock_starts_at_first_value() {
        let (mut c, feed) = SimClock::new();
        assert_eq!(c.now_ns(), None);
        feed.set(5_000_000_000);
        assert_eq!(c.now_ns(), Some(0));
        feed.set(5_001_000_000);
        assert_eq!(c.wait_until(1_000_000), Some(1_000_000));
        assert_eq!(feed.origin_ns(), Some(5_000_000_000));
        assert_eq!(feed.latest_ns(), Some(5_001_000_000));
        // Parked at loop time 1 ms while /clock went on to 9 s: it resumes at 1 ms.
        feed.set(9_000_000_000);
        feed.rebase(1_000_000);
        assert_eq!(feed.clock().now_ns(), Some(1_000_000));
    }

    #[test]
    fn a_waiting_loop_wakes_on_each_clock_value() {
        let (mut c, feed) = SimClock::new();
        feed.set(1_000_000_000);
        let waiter = std::thread::spawn(move || {
            // As the loop does: wait again until the clock has reached the deadline (a wait may
            // end early, at MAX_WAIT_NS); each new value wakes it.
            (1..=20)
                .map(|k| {
                    loop {
                        if let Some(n) = c.wait_until(k * 1_000_000)
                            && n >= k * 1_000_000
                        {
                            break Some(n);
                        }
                    }
                })
                .collect::<Vec<_>>()
        });
        let mut got = Vec::new();
        for k in 1..=20 {
            std::thread::sleep(std::time::Duration::from_millis(1));
            feed.set(1_000_000_000 + k * 1_000_000);
        }
        got.extend(waiter.join().unwrap());
        for (k, now) in got.into_iter().enumerate() {
            let k = k as i64 + 1;
            assert!(now.is_some_and(|n| n >= k * 1_000_000), "{k}: {now:?}");
        }
    }

    #[test]
    fn a_resumed_steady_clock_starts_where_it_was_parked() {
        let mut c = SteadyClock::resumed_at(7_000_000_000);
        let now = c.now_ns().unwrap_or(0);
        assert!((7_000_000_000..7_100_000_000).contains(&now), "{now}");
    }
}
