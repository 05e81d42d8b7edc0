//! The loop's signal to the publishing side that a batch of ticks is queued, made so that a
//! tick on the monotonic clock costs the loop no system call and no cross-core wake-up. It
//! serves a loop on a thread of its own; a loop shared with the publishing thread
//! ([`super::shared`]) signals only when it starts and when its watchdog runs ticks.
//!
//! The publishing thread knows when the next batch is due: the loop tells it the monotonic time
//! of its next deadline. It sleeps on its own timer until that time plus a lead, and finds the
//! batch queued. Only when it is not (the loop ran late, or the loop's clock is `/clock`, whose
//! times say nothing about the monotonic clock) does it block on an eventfd, after setting a
//! flag that asks the loop to write it. The loop then pays one counter write; otherwise a
//! store and a fence. A thread woken by another core's write costs both cores an
//! inter-processor interrupt (on a VM, an exit to the hypervisor), which is what this saves;
//! a thread woken by its own timer costs its own core only.
//!
//! The lead tracks the 95th percentile of how late after its deadline the loop queues a batch
//! (stochastic approximation of a quantile): a wake-up that finds nothing raises it by
//! 19 [`LEAD_STEP_NS`], one that finds its batch lowers it by one, so it settles where 1 wake-up
//! in 20 comes early. Such a wake-up waits for the signal, so publishing is never more than
//! the lead later than with a signal per batch, and a late loop is published as soon as it
//! queues. The lead stays within [`MIN_LEAD_NS`] and half a period. The waiting thread sets its
//! timer slack to 1 ns ([`super::clock::precise_timer_slack`]): the default 50 µs of a normal
//! thread would add to every wake-up.
//!
//! The flag and the queue form a Dekker pair: the loop pushes, then (fence) reads the flag; the
//! waiter sets the flag, then (fence) looks at the queue. With a sequentially consistent fence
//! on both sides at least one sees the other's write, so no batch waits for the timeout.

use std::io;
use std::os::fd::OwnedFd;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicI64, Ordering, fence};
use std::time::Duration;

use rustix::event::{EventfdFlags, PollFd, PollFlags, eventfd, poll};

use super::clock::{monotonic_ns, sleep_until_monotonic, timespec};

/// The lead's floor (ns).
pub const MIN_LEAD_NS: i64 = 2_000;

/// The lead's step down per wake-up that finds its batch (ns); 19 steps up per one that does
/// not (the 95th percentile).
pub const LEAD_STEP_NS: i64 = 1_000;

/// Steps up per wake-up that comes early: q / (1 − q) for the quantile q = 0.95.
const LEAD_STEPS_UP: i64 = 19;

const UNKNOWN: i64 = i64::MIN;

#[derive(Debug)]
struct Shared {
    /// Monotonic time (ns) of the loop's next deadline, or [`UNKNOWN`].
    next_due_ns: AtomicI64,
    /// Set by a waiter that blocks on `fd`; the loop writes `fd` only when it is set.
    waiting: AtomicBool,
    fd: OwnedFd,
}

/// The loop's half: called after each batch of ticks.
#[derive(Clone, Debug)]
pub struct WakeNotifier(Arc<Shared>);

/// The publishing side's half.
#[derive(Debug)]
pub struct WakeWaiter {
    shared: Arc<Shared>,
    /// Wake-up time after the due time (ns), adapted as the module doc says.
    lead_ns: i64,
    /// Half the tick period: the lead's cap (ns).
    max_lead_ns: i64,
    /// The due time of the last wait: one not yet moved on is the loop's previous batch, read
    /// between the loop's push and its store of the next due time.
    seen_due_ns: i64,
}

/// How a [`WakeWaiter::wait`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Woken {
    /// The batch was there at the timed wake-up.
    OnTime,
    /// The loop's write woke the waiter (the batch was late, or no due time was known).
    Signalled,
    /// Nothing came within the timeout.
    TimedOut,
}

/// A notifier and a waiter for a loop ticking every `period_ns`.
pub fn wake_pair(period_ns: i64) -> io::Result<(WakeNotifier, WakeWaiter)> {
    let fd = eventfd(0, EventfdFlags::CLOEXEC | EventfdFlags::NONBLOCK)?;
    let shared = Arc::new(Shared {
        next_due_ns: AtomicI64::new(UNKNOWN),
        waiting: AtomicBool::new(false),
        fd,
    });
    let max_lead_ns = (period_ns / 2).max(MIN_LEAD_NS);
    Ok((
        WakeNotifier(shared.clone()),
        WakeWaiter {
            shared,
            lead_ns: MIN_LEAD_NS,
            max_lead_ns,
            seen_due_ns: UNKNOWN,
        },
    ))
}

impl WakeNotifier {
    /// A batch of ticks is queued; `next_due_ns` is the monotonic time of the next deadline
    /// (`None` when the loop's clock is not the monotonic one).
    pub fn batch_queued(&self, next_due_ns: Option<i64>) {
        let s = &self.0;
        s.next_due_ns
            .store(next_due_ns.unwrap_or(UNKNOWN), Ordering::Release);
        // Orders the queue's push (before this call) before the flag's read: see the module doc.
        fence(Ordering::SeqCst);
        if s.waiting.load(Ordering::Relaxed) && s.waiting.swap(false, Ordering::AcqRel) {
            // A counter write; never blocks short of 2^64 pending wake-ups.
            let _ = rustix::io::write(&s.fd, &1u64.to_ne_bytes());
        }
    }

    /// Marks the due time unknown (the loop stops): the waiter then blocks on the signal.
    pub fn stopped(&self) {
        self.0.next_due_ns.store(UNKNOWN, Ordering::Release);
    }
}

impl WakeWaiter {
    /// The current lead (ns).
    pub fn lead_ns(&self) -> i64 {
        self.lead_ns
    }

    /// Waits until `queued()` holds, for at most `timeout`: on the timer to the due time plus
    /// the lead when a due time is known, else (or if the batch is not there then) on the
    /// loop's signal.
    pub fn wait(&mut self, mut queued: impl FnMut() -> bool, timeout: Duration) -> Woken {
        let s = &*self.shared;
        let timeout_ns = i64::try_from(timeout.as_nanos()).unwrap_or(i64::MAX);
        let start = monotonic_ns();
        let mut due = s.next_due_ns.load(Ordering::Acquire);
        if due == self.seen_due_ns {
            due = UNKNOWN;
        } else {
            self.seen_due_ns = due;
        }
        if due != UNKNOWN {
            if queued() {
                return Woken::OnTime;
            }
            let at = due.saturating_add(self.lead_ns);
            if at > start {
                sleep_until_monotonic(at.min(start.saturating_add(timeout_ns)));
            }
            if queued() {
                self.lead_ns = (self.lead_ns - LEAD_STEP_NS).max(MIN_LEAD_NS);
                return Woken::OnTime;
            }
            self.lead_ns = (self.lead_ns + LEAD_STEPS_UP * LEAD_STEP_NS).min(self.max_lead_ns);
        }
        s.waiting.store(true, Ordering::Relaxed);
        fence(Ordering::SeqCst);
        if queued() {
            s.waiting.store(false, Ordering::Relaxed);
            return Woken::OnTime;
        }
        let left = timeout_ns.saturating_sub(monotonic_ns() - start).max(0);
        let mut fds = [PollFd::new(&s.fd, PollFlags::IN)];
        let _ = poll(&mut fds, Some(&timespec(left)));
        let mut buf = [0u8; 8];
        let signalled = rustix::io::read(&s.fd, &mut buf).is_ok();
        s.waiting.store(false, Ordering::Relaxed);
        if signalled || queued() {
            Woken::Signalled
        } else {
            Woken::TimedOut
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicU64;

    const PERIOD_NS: i64 = 1_000_000;

    /// Without a due time, every batch is signalled, and no signal is lost between the
    /// waiter's look at the queue and its block (the Dekker pair): 20,000 batches, each
    /// waited for with a 10 s timeout that no wait reaches.
    #[test]
    fn no_batch_waits_for_the_timeout() {
        let (notify, mut waiter) = wake_pair(PERIOD_NS).unwrap();
        let queued = Arc::new(AtomicU64::new(0));
        const N: u64 = 20_000;
        let producer = {
            let queued = queued.clone();
            std::thread::spawn(move || {
                for i in 0..N {
                    queued.fetch_add(1, Ordering::Release);
                    notify.batch_queued(None);
                    if i % 7 == 0 {
                        std::thread::yield_now();
                    }
                }
            })
        };
        let mut taken = 0;
        let mut timed_out = 0;
        while taken < N {
            if waiter.wait(
                || queued.load(Ordering::Acquire) > taken,
                Duration::from_secs(10),
            ) == Woken::TimedOut
            {
                timed_out += 1;
                break;
            }
            taken = queued.load(Ordering::Acquire);
        }
        producer.join().unwrap();
        assert_eq!((taken, timed_out), (N, 0));
    }

    /// With a due time, the waiter sleeps on its own timer to due + lead and finds the batch
    /// there: no signal, and not before due + lead (`clock_nanosleep` never wakes early).
    #[test]
    fn a_known_due_time_is_slept_to() {
        let (notify, mut waiter) = wake_pair(PERIOD_NS).unwrap();
        let due = monotonic_ns() + 3_000_000;
        notify.batch_queued(Some(due));
        let lead = waiter.lead_ns();
        let mut looks = 0;
        // Queued from the second look on: the first is before the sleep.
        let woken = waiter.wait(
            || {
                looks += 1;
                looks > 1
            },
            Duration::from_secs(1),
        );
        assert_eq!(woken, Woken::OnTime);
        assert!(monotonic_ns() >= due + lead);
        assert!(!notify.0.waiting.load(Ordering::Relaxed));
        // Found on time: the lead steps down, not below its floor.
        assert_eq!(waiter.lead_ns(), (lead - LEAD_STEP_NS).max(MIN_LEAD_NS));
    }

    /// A timed wake-up that comes before the batch raises the lead by 19 steps (the 95th
    /// percentile's rate), up to half a period; the waiter then waits for the signal.
    #[test]
    fn an_early_wake_up_raises_the_lead_to_at_most_half_a_period() {
        let (notify, mut waiter) = wake_pair(PERIOD_NS).unwrap();
        let mut leads = vec![waiter.lead_ns()];
        for _ in 0..40 {
            notify.batch_queued(Some(monotonic_ns()));
            let woken = waiter.wait(|| false, Duration::from_millis(1));
            assert_eq!(woken, Woken::TimedOut);
            leads.push(waiter.lead_ns());
        }
        assert_eq!(leads[1], MIN_LEAD_NS + LEAD_STEPS_UP * LEAD_STEP_NS);
        assert_eq!(*leads.last().unwrap(), PERIOD_NS / 2);
        assert!(leads.windows(2).all(|w| w[1] >= w[0]));
    }

    /// A due time already read is the previous batch's (the loop had pushed but not yet stored
    /// the next one): it is not slept to and does not move the lead. (A timed wake-up would
    /// look at the queue once more and, finding nothing, raise the lead.)
    #[test]
    fn a_due_time_seen_before_is_not_slept_to() {
        let (notify, mut waiter) = wake_pair(PERIOD_NS).unwrap();
        notify.batch_queued(Some(monotonic_ns() + 2_000_000));
        assert_eq!(waiter.wait(|| true, Duration::from_secs(1)), Woken::OnTime);
        let lead = waiter.lead_ns();
        let mut looks = 0;
        let woken = waiter.wait(
            || {
                looks += 1;
                false
            },
            Duration::from_millis(1),
        );
        assert_eq!(woken, Woken::TimedOut);
        // After setting the flag and after the block: no timed look.
        assert_eq!(looks, 2);
        assert_eq!(waiter.lead_ns(), lead);
    }

    /// A stopped loop leaves no due time: the waiter blocks on the signal (so a parked loop is
    /// not polled on a stale schedule), and `batch_queued` after it writes the signal.
    #[test]
    fn a_stopped_loop_is_waited_for_on_the_signal() {
        let (notify, mut waiter) = wake_pair(PERIOD_NS).unwrap();
        notify.batch_queued(Some(monotonic_ns() + 1_000_000));
        notify.stopped();
        let queued = Arc::new(AtomicBool::new(false));
        let resume = {
            let (notify, queued) = (notify.clone(), queued.clone());
            std::thread::spawn(move || {
                std::thread::sleep(Duration::from_millis(20));
                queued.store(true, Ordering::Release);
                notify.batch_queued(None);
            })
        };
        let woken = waiter.wait(|| queued.load(Ordering::Acquire), Duration::from_secs(10));
        resume.join().unwrap();
        assert_eq!(woken, Woken::Signalled);
    }
}
