//! The loop shared by two threads, for a loop at the default scheduling policy: the publishing
//! thread runs each tick itself as it wakes at the tick's deadline ([`SharedLoop::turn`]), and
//! the loop thread is a watchdog ([`SharedLoop::watch`]) that runs the ticks the publishing
//! thread has left [`GRACE_TICKS`] periods late (a publish held up by DDS), and every tick
//! after them on time until that thread is back.
//!
//! Why: a thread woken by its own timer costs its core more CPU than the model's tick (on a VM
//! several times more: the exit to the hypervisor and the context switch; `docs/performance.md`
//! has the figures), and a loop thread beside a publishing thread is two such wake-ups a tick
//! where one thread doing both is one. A real-time loop (`realtime_priority`) keeps a thread of
//! its own that never calls DDS; at the default policy the loop has no deadline it could be
//! guaranteed, and the watchdog bounds what a stalled publish holds the model up by: a tick is
//! at most the grace plus one watchdog wake-up late.
//!
//! The core is behind a mutex that each tick takes once, uncontended except in the rare tick
//! that both threads reach at once: the publishing thread then leaves it to the watchdog
//! (`try_lock`). The watchdog sleeps to the next deadline plus the grace, so while the
//! publishing thread keeps up it wakes once every [`GRACE_TICKS`] ticks.

use std::sync::atomic::{AtomicI64, AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard, TryLockError};

use super::clock::{Clock, MAX_WAIT_NS, SteadyClock, monotonic_ns, sleep_until_monotonic};
use super::core::RtCore;
use super::stats::RtStats;
use super::wake::WakeNotifier;

/// The watchdog's grace, in tick periods: a tick this late is the watchdog's to run.
pub const GRACE_TICKS: i64 = 10;

const UNKNOWN: i64 = i64::MIN;

/// The running loop: its state and the clock its deadlines are on.
struct Running {
    core: RtCore,
    clock: SteadyClock,
}

impl Running {
    /// Runs every due tick; returns how many, and the monotonic time of the next deadline.
    fn run_due(&mut self, now: i64) -> (u32, i64) {
        let n = self.core.run_due(now);
        (n, self.next_due())
    }

    fn next_due(&self) -> i64 {
        let loop_ns = self.core.deadline_ns(self.core.next_tick());
        self.clock.monotonic_at(loop_ns).unwrap_or(UNKNOWN)
    }
}

/// The loop between its two threads (see the module doc). Empty while no loop runs: the
/// publishing thread then waits on its signal instead.
pub struct SharedLoop {
    running: Mutex<Option<Running>>,
    /// Monotonic time (ns) of the next deadline, or `UNKNOWN` while empty.
    next_due_ns: AtomicI64,
    /// Turns the publishing thread has taken (the watchdog hands the loop back when it moves).
    turns: AtomicU64,
    /// Ticks the watchdog has run.
    watched_ticks: AtomicU64,
}

impl Default for SharedLoop {
    fn default() -> Self {
        Self {
            running: Mutex::new(None),
            next_due_ns: AtomicI64::new(UNKNOWN),
            turns: AtomicU64::new(0),
            watched_ticks: AtomicU64::new(0),
        }
    }
}

impl SharedLoop {
    fn lock(&self) -> MutexGuard<'_, Option<Running>> {
        self.running.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Whether a loop runs here (the publishing thread then takes its turns).
    pub fn is_running(&self) -> bool {
        self.next_due_ns.load(Ordering::Acquire) != UNKNOWN
    }

    /// Ticks the watchdog has run (the rest were the publishing thread's).
    pub fn watched_ticks(&self) -> u64 {
        self.watched_ticks.load(Ordering::Relaxed)
    }

    /// The publishing thread's turn: sleeps to the next deadline and runs the ticks due, unless
    /// the watchdog is running them. Returns false at once if no loop runs here.
    pub fn turn(&self) -> bool {
        let due = self.next_due_ns.load(Ordering::Acquire);
        if due == UNKNOWN {
            return false;
        }
        let now = monotonic_ns();
        if due > now {
            sleep_until_monotonic(due.min(now.saturating_add(MAX_WAIT_NS)));
        }
        self.turns.fetch_add(1, Ordering::Relaxed);
        let mut guard = match self.running.try_lock() {
            Ok(g) => g,
            Err(TryLockError::Poisoned(e)) => e.into_inner(),
            // The watchdog holds it: it runs the ticks due.
            Err(TryLockError::WouldBlock) => return true,
        };
        if let Some(r) = guard.as_mut()
            && let Some(now) = r.clock.now_ns()
        {
            let (_, next) = r.run_due(now);
            self.next_due_ns.store(next, Ordering::Release);
        }
        true
    }

    /// The watchdog, on the loop thread: puts `core` here on `clock`, runs the ticks the
    /// publishing thread leaves [`GRACE_TICKS`] late until `stop()` holds, then takes the core
    /// back out and returns it. `wake` is signalled when the loop starts and after each batch
    /// the watchdog runs, so a publishing thread blocked on it takes its turns again.
    pub fn watch(
        &self,
        core: RtCore,
        clock: SteadyClock,
        wake: Option<&WakeNotifier>,
        stop: impl Fn() -> bool,
    ) -> Option<RtCore> {
        let period_ns = core.deadline_ns(1);
        let grace_ns = GRACE_TICKS.saturating_mul(period_ns);
        let stats = core.stats().clone();
        {
            let r = Running { core, clock };
            self.next_due_ns.store(r.next_due(), Ordering::Release);
            *self.lock() = Some(r);
        }
        if let Some(w) = wake {
            w.batch_queued(None);
        }
        let mut takeover = false;
        let mut turns = self.turns.load(Ordering::Relaxed);
        while !stop() {
            let due = self.next_due_ns.load(Ordering::Acquire);
            let at = if takeover {
                due
            } else {
                due.saturating_add(grace_ns)
            };
            let now = monotonic_ns();
            if at > now {
                sleep_until_monotonic(at.min(now.saturating_add(MAX_WAIT_NS)));
            }
            let seen = self.turns.load(Ordering::Relaxed);
            let mut guard = self.lock();
            let Some(r) = guard.as_mut() else { break };
            let Some(now) = r.clock.now_ns() else {
                continue;
            };
            let oldest = r.core.deadline_ns(r.core.next_tick());
            let overdue = now.saturating_sub(oldest) >= grace_ns;
            if overdue || takeover {
                if overdue {
                    // Once per stall: a takeover still on is the same one.
                    RtStats::add(&stats.watchdog_takeovers, u64::from(!takeover));
                }
                let (n, next) = r.run_due(now);
                self.next_due_ns.store(next, Ordering::Release);
                self.watched_ticks
                    .fetch_add(u64::from(n), Ordering::Relaxed);
                if let Some(w) = wake {
                    w.batch_queued(None);
                }
            }
            // Back to watching once the publishing thread has taken a turn since the last look.
            takeover = overdue || (takeover && seen == turns);
            turns = seen;
        }
        self.next_due_ns.store(UNKNOWN, Ordering::Release);
        self.lock().take().map(|r| r.core)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::running::RunningParams;
    use crate::rt::{Capacities, ResetPoint, RtIo, rt_pair};
    use std::sync::Arc;
    use std::sync::atomic::AtomicBool;
    use std::time::{Duration, Instant};

    /// Every bounded wait of these tests (s): far beyond what any condition needs.
    const LIMIT: Duration = Duration::from_secs(20);

    fn loop_at_1khz() -> (RtCore, RtIo) {
        let start = ResetPoint::limit_cycle(RunningParams::marathon()).unwrap();
        rt_pair(start, start.speed, 1000.0, Capacities::default()).unwrap()
    }

    /// The two threads of the shared loop: the watchdog, and a publishing thread taking turns
    /// while `publishing` holds (else it idles, as one held up by a publish).
    struct Threads {
        shared: Arc<SharedLoop>,
        stop: Arc<AtomicBool>,
        publishing: Arc<AtomicBool>,
        watchdog: std::thread::JoinHandle<Option<RtCore>>,
        publisher: std::thread::JoinHandle<()>,
    }

    impl Threads {
        fn start(core: RtCore) -> Self {
            let shared = Arc::new(SharedLoop::default());
            let stop = Arc::new(AtomicBool::new(false));
            let publishing = Arc::new(AtomicBool::new(true));
            let (s, st) = (shared.clone(), stop.clone());
            let watchdog = std::thread::spawn(move || {
                s.watch(core, SteadyClock::start(), None, || {
                    st.load(Ordering::Relaxed)
                })
            });
            let (s, st, p) = (shared.clone(), stop.clone(), publishing.clone());
            let publisher = std::thread::spawn(move || {
                while !st.load(Ordering::Relaxed) {
                    if !(p.load(Ordering::Relaxed) && s.turn()) {
                        std::thread::sleep(Duration::from_micros(200));
                    }
                }
            });
            Self {
                shared,
                stop,
                publishing,
                watchdog,
                publisher,
            }
        }

        fn stop(self) -> Option<RtCore> {
            self.stop.store(true, Ordering::Relaxed);
            self.publisher.join().unwrap();
            self.watchdog.join().unwrap()
        }
    }

    /// Pops ticks until `n` more have come (bounded by [`LIMIT`]); checks that they continue
    /// `next` with no gap and no repeat.
    fn take_ticks(io: &mut RtIo, next: &mut u64, n: u64) {
        let t0 = Instant::now();
        let end = *next + n;
        while *next < end {
            assert!(
                t0.elapsed() < LIMIT,
                "only {next} of {end} ticks within {LIMIT:?}"
            );
            match io.samples.pop() {
                Ok(r) => {
                    assert_eq!(r.k, *next, "ticks out of order");
                    *next += 1;
                }
                Err(_) => std::thread::sleep(Duration::from_millis(1)),
            }
        }
    }

    /// The publishing thread's turns run each tick once, in order; stopped, the watchdog hands
    /// back the core with every tick it ran accounted for, and the slot is empty again.
    #[test]
    fn the_publishing_thread_runs_each_tick_once() {
        let (core, mut io) = loop_at_1khz();
        let threads = Threads::start(core);
        let mut next = 0;
        take_ticks(&mut io, &mut next, 300);
        let shared = threads.shared.clone();
        let core = threads.stop().expect("the core back");
        let left = core.next_tick() - next;
        take_ticks(&mut io, &mut next, left);
        assert!(io.samples.pop().is_err());
        assert!(!shared.is_running());
        assert!(!shared.turn(), "no turn without a loop");
    }

    /// A publishing thread that stops taking turns (a publish held up by DDS): the watchdog
    /// takes the ticks over, each still run once and in order; back, the publishing thread
    /// takes them again and the watchdog only watches.
    #[test]
    fn the_watchdog_takes_over_from_a_stalled_publisher_and_hands_back() {
        let (core, mut io) = loop_at_1khz();
        let stats = core.stats().clone();
        let threads = Threads::start(core);
        let mut next = 0;
        take_ticks(&mut io, &mut next, 50);
        threads.publishing.store(false, Ordering::Relaxed);
        // 200 ticks with no turn taken: the watchdog's.
        take_ticks(&mut io, &mut next, 200);
        assert!(RtStats::get(&stats.watchdog_takeovers) >= 1);
        assert!(threads.shared.watched_ticks() >= 150);
        threads.publishing.store(true, Ordering::Relaxed);
        // Handed back: a stretch of 100 ticks in which the watchdog ran none (on a loaded
        // machine a late turn can hand some to it again, so wait for such a stretch).
        let t0 = Instant::now();
        loop {
            assert!(t0.elapsed() < LIMIT, "the watchdog kept the ticks");
            let before = threads.shared.watched_ticks();
            take_ticks(&mut io, &mut next, 100);
            if threads.shared.watched_ticks() == before {
                break;
            }
        }
        let core = threads.stop().expect("the core back");
        let left = core.next_tick() - next;
        take_ticks(&mut io, &mut next, left);
        assert_eq!(RtStats::get(&stats.sample_drops), 0);
    }
}
