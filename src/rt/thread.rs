//! The loop thread: sleeps to absolute deadlines t_k = k / rate_hz on a [`Clock`], processes
//! every due tick with [`RtCore::run_due`], then wakes the publishing side; or, sharing the
//! loop with the publishing thread ([`RtThread::spawn_shared`]), its watchdog.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;

use super::clock::{Clock, SteadyClock};
use super::core::RtCore;
use super::shared::SharedLoop;
use super::wake::WakeNotifier;

/// Opt-in real-time settings; each failure only produces a warning.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RtOptions {
    /// SCHED_FIFO priority 1–99 of the loop thread (0 = leave the default policy).
    pub priority: u8,
    /// `mlockall(MCL_CURRENT | MCL_FUTURE)` before the first tick.
    pub lock_memory: bool,
}

/// Applies `opts` to the calling thread; returns one message per setting that failed.
pub fn apply_rt_options(opts: RtOptions) -> Vec<String> {
    let mut warnings = Vec::new();
    if opts.lock_memory {
        use rustix::mm::{MlockAllFlags, mlockall};
        if let Err(e) = mlockall(MlockAllFlags::CURRENT | MlockAllFlags::FUTURE) {
            warnings.push(format!(
                "lock_memory: mlockall failed ({e}); running with pageable memory (needs CAP_IPC_LOCK or a memlock limit)"
            ));
        }
    }
    if opts.priority > 0
        && let Err(e) = set_current_fifo(opts.priority)
    {
        warnings.push(format!(
            "realtime_priority: {e}; running with the default scheduler (needs CAP_SYS_NICE or an rtprio limit)"
        ));
    }
    warnings
}

/// Puts the calling thread on SCHED_FIFO at `priority` (1–99). Threads it creates afterwards
/// inherit the policy (pthreads' default, PTHREAD_INHERIT_SCHED): this is how threads that a
/// library starts, such as RustDDS's, are given a priority.
pub fn set_current_fifo(priority: u8) -> Result<(), String> {
    use thread_priority::{
        RealtimeThreadSchedulePolicy, ThreadPriority, ThreadPriorityValue, ThreadSchedulePolicy,
        set_thread_priority_and_policy, thread_native_id,
    };
    let value = ThreadPriorityValue::try_from(priority.clamp(1, 99))
        .map_err(|e| format!("SCHED_FIFO {priority}: {e}"))?;
    set_thread_priority_and_policy(
        thread_native_id(),
        ThreadPriority::Crossplatform(value),
        ThreadSchedulePolicy::Realtime(RealtimeThreadSchedulePolicy::Fifo),
    )
    .map_err(|e| format!("SCHED_FIFO {priority} refused ({e:?})"))
}

/// Returns the calling thread to the default policy (SCHED_OTHER) if it inherited a real-time
/// one: for a thread of long computations that must not hold a core against the system.
pub fn leave_realtime() -> Result<(), String> {
    use thread_priority::{
        NormalThreadSchedulePolicy, ThreadPriority, ThreadPriorityOsValue, ThreadSchedulePolicy,
        set_thread_priority_and_policy, thread_native_id, thread_schedule_policy,
    };
    match thread_schedule_policy() {
        Ok(ThreadSchedulePolicy::Realtime(_)) => set_thread_priority_and_policy(
            thread_native_id(),
            // Static priority 0 and nice 0: the default thread's.
            ThreadPriority::Os(ThreadPriorityOsValue::default()),
            ThreadSchedulePolicy::Normal(NormalThreadSchedulePolicy::Other),
        )
        .map_err(|e| format!("SCHED_OTHER refused ({e:?})")),
        Ok(ThreadSchedulePolicy::Normal(_)) => Ok(()),
        Err(e) => Err(format!("scheduling policy unknown ({e:?})")),
    }
}

/// A running loop thread.
pub struct RtThread {
    stop: Arc<AtomicBool>,
    handle: Option<JoinHandle<Option<RtCore>>>,
}

impl RtThread {
    /// Starts the loop. `wake` is told after each batch of ticks, with the monotonic time of
    /// the next deadline, so the publishing side can sleep to it. Returns the thread and the
    /// warnings of [`apply_rt_options`].
    pub fn spawn<C: Clock + 'static>(
        core: RtCore,
        clock: C,
        opts: RtOptions,
        wake: Option<WakeNotifier>,
    ) -> std::io::Result<(Self, Vec<String>)> {
        Self::spawn_with(core, move || clock, opts, wake)
    }

    /// As [`Self::spawn`], with the clock made on the loop thread by `make_clock` once `opts`
    /// are applied: `mlockall` faults in every mapped page of the process (tens of ms, more
    /// under load, before the thread has its real-time priority), and a clock started before it
    /// would make the first tick that late, then catch up the ticks it missed at once.
    pub fn spawn_with<C: Clock + 'static>(
        mut core: RtCore,
        make_clock: impl FnOnce() -> C + Send + 'static,
        opts: RtOptions,
        wake: Option<WakeNotifier>,
    ) -> std::io::Result<(Self, Vec<String>)> {
        Self::start(make_clock, opts, move |mut clock, stop| {
            while !stop.load(Ordering::Relaxed) {
                let deadline = core.deadline_ns(core.next_tick());
                let Some(now) = clock.wait_until(deadline) else {
                    continue;
                };
                if core.run_due(now) > 0
                    && let Some(w) = &wake
                {
                    w.batch_queued(clock.monotonic_at(core.deadline_ns(core.next_tick())));
                }
            }
            if let Some(w) = &wake {
                w.stopped();
            }
            Some(core)
        })
    }

    /// Starts the loop in `shared`, the publishing thread taking each tick as it wakes at its
    /// deadline and this thread the watchdog ([`SharedLoop::watch`]); for a loop at the default
    /// policy on the steady clock, made on this thread by `make_clock` once `opts` are applied.
    pub fn spawn_shared(
        core: RtCore,
        make_clock: impl FnOnce() -> SteadyClock + Send + 'static,
        opts: RtOptions,
        shared: Arc<SharedLoop>,
        wake: Option<WakeNotifier>,
    ) -> std::io::Result<(Self, Vec<String>)> {
        Self::start(make_clock, opts, move |clock, stop| {
            let core = shared.watch(core, clock, wake.as_ref(), || stop.load(Ordering::Relaxed));
            if let Some(w) = &wake {
                w.stopped();
            }
            core
        })
    }

    /// The thread `qg-rt`: applies `opts`, makes the clock, then runs `body` until the stop
    /// flag it is given is set. Returns once the clock runs, so the caller's return means the
    /// loop's origin is set.
    fn start<C: Clock + 'static>(
        make_clock: impl FnOnce() -> C + Send + 'static,
        opts: RtOptions,
        body: impl FnOnce(C, &AtomicBool) -> Option<RtCore> + Send + 'static,
    ) -> std::io::Result<(Self, Vec<String>)> {
        let stop = Arc::new(AtomicBool::new(false));
        let stop_rt = stop.clone();
        let (warn_tx, warn_rx) = std::sync::mpsc::sync_channel(1);
        let handle = std::thread::Builder::new()
            .name("qg-rt".into())
            .spawn(move || {
                let warnings = apply_rt_options(opts);
                let clock = make_clock();
                let _ = warn_tx.send(warnings);
                drop(warn_tx);
                body(clock, &stop_rt)
            })?;
        let warnings = warn_rx.recv().unwrap_or_default();
        Ok((
            Self {
                stop,
                handle: Some(handle),
            },
            warnings,
        ))
    }

    /// Asks the loop to stop; it ends within one tick or [`super::clock::MAX_WAIT_NS`] (a
    /// watchdog: within [`super::shared::GRACE_TICKS`] ticks).
    pub fn request_stop(&self) {
        self.stop.store(true, Ordering::Relaxed);
    }

    /// Stops the loop and returns its state (`None` if the thread panicked).
    pub fn join(mut self) -> Option<RtCore> {
        self.request_stop();
        self.handle.take().and_then(|h| h.join().ok().flatten())
    }
}

impl Drop for RtThread {
    fn drop(&mut self) {
        self.request_stop();
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}
