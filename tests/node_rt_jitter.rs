//! The loop's samples are the exact model state at the tick grid t_k = k / rate_hz, whatever
//! the wake-up times: a run with random wake-up delays up to 2 ms publishes the same states at
//! the same stamps as an unjittered run (to 1e-9), and no tick is skipped. No DDS involved.
//!
//! If the loop advanced by the measured wake-up interval instead of to t_k, the stamps would
//! differ by up to 2 ms and the states by ẋ·2 ms ≈ 1 cm.

use std::collections::VecDeque;

use quartic_gait::analysis::regulation::SpeedController;
use quartic_gait::model::running::RunningParams;
use quartic_gait::rt::{
    Capacities, Clock, EventRecord, ResetPoint, RtOptions, RtStats, RtThread, Target, TickRecord,
    rt_pair,
};
use quartic_gait::sim::EventKind;

const RATE_HZ: f64 = 1000.0;
const TICKS: u64 = 4000;
const MAX_DELAY_NS: u64 = 2_000_000;

/// A small deterministic PRNG (xorshift64*).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn delay(&mut self) -> i64 {
        (self.next() % (MAX_DELAY_NS + 1)) as i64
    }
}

fn start() -> ResetPoint {
    ResetPoint::limit_cycle(RunningParams::marathon()).expect("marathon limit cycle")
}

fn caps() -> Capacities {
    Capacities {
        samples: TICKS as usize + 16,
        events: 4096,
        ..Capacities::default()
    }
}

fn drain(io: &mut quartic_gait::rt::RtIo) -> (Vec<TickRecord>, Vec<EventRecord>) {
    let mut s = Vec::new();
    while let Ok(r) = io.samples.pop() {
        s.push(r);
    }
    let mut e = Vec::new();
    while let Ok(r) = io.events.pop() {
        e.push(r);
    }
    (s, e)
}

/// A `cmd_vel` of 5.0 m/s: the speed controller, built off the loop.
fn regulated() -> Target {
    Target::regulated(SpeedController::new(&RunningParams::marathon(), 5.0).expect("controller"))
}

/// Unjittered: one wake-up exactly at each deadline.
fn reference() -> (Vec<TickRecord>, Vec<EventRecord>) {
    reference_with(None)
}

fn reference_with(target: Option<Target>) -> (Vec<TickRecord>, Vec<EventRecord>) {
    let p = start();
    let (mut core, mut io) = rt_pair(p, p.speed, RATE_HZ, caps()).expect("core");
    if let Some(t) = target {
        io.targets.write(t);
    }
    for k in 0..TICKS {
        assert_eq!(core.run_due(core.deadline_ns(k)), 1);
    }
    drain(&mut io)
}

fn assert_same(a: &[TickRecord], b: &[TickRecord], ea: &[EventRecord], eb: &[EventRecord]) {
    assert_eq!(a.len(), TICKS as usize);
    assert_eq!(b.len(), TICKS as usize);
    for (k, (ra, rb)) in a.iter().zip(b).enumerate() {
        assert_eq!(ra.k, k as u64, "tick skipped or repeated");
        assert_eq!(rb.k, k as u64, "tick skipped or repeated");
        assert_eq!(ra.sample.t, k as f64 / RATE_HZ);
        assert_eq!(ra.sample.t, rb.sample.t, "stamp differs at tick {k}");
        assert_eq!(ra.sample.phase, rb.sample.phase);
        assert_eq!(ra.sample.stride, rb.sample.stride);
        for i in 0..4 {
            assert!(
                (ra.sample.x[i] - rb.sample.x[i]).abs() <= 1e-9,
                "state[{i}] differs at tick {k}: {} vs {}",
                ra.sample.x[i],
                rb.sample.x[i]
            );
        }
        assert!((ra.sample.force - rb.sample.force).norm() <= 1e-9);
    }
    assert!(ea.len() >= 3 * 8, "a 4 s run has many strides");
    assert_eq!(ea.len(), eb.len());
    for (x, y) in ea.iter().zip(eb) {
        assert_eq!(x.event.kind, y.event.kind);
        assert!((x.event.t - y.event.t).abs() <= 1e-9);
        assert!((x.event.x - y.event.x).norm() <= 1e-9);
    }
}

#[test]
fn jittered_wakeups_publish_the_same_states_at_the_same_stamps() {
    jittered(None);
}

#[test]
fn jittered_wakeups_under_speed_regulation_publish_the_same_states() {
    // δ is set at each exact apex from the apex state, so it too is independent of wake-ups.
    let (samples, events) = jittered(Some(regulated()));
    let deltas: std::collections::BTreeSet<u64> = samples
        .iter()
        .map(|r| r.sample.amplitude.to_bits())
        .collect();
    assert!(deltas.len() >= 5, "the controller changed δ at every apex");
    assert!(events.iter().any(|e| e.event.kind == EventKind::Apex));
}

fn jittered(target: Option<Target>) -> (Vec<TickRecord>, Vec<EventRecord>) {
    let (ra, ea) = reference_with(target);
    let p = start();
    let (mut core, mut io) = rt_pair(p, p.speed, RATE_HZ, caps()).expect("core");
    if let Some(t) = target {
        io.targets.write(t);
    }
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut wakeups = 0;
    while core.next_tick() < TICKS {
        let deadline = core.deadline_ns(core.next_tick());
        let now = deadline + rng.delay();
        // Never process past the last tick of the comparison.
        let now = now.min(core.deadline_ns(TICKS - 1));
        assert!(core.run_due(now) >= 1);
        wakeups += 1;
    }
    let (rb, eb) = drain(&mut io);
    assert!(wakeups < TICKS, "the delays made some wake-ups catch up");
    assert!(RtStats::get(&io.stats.overruns) > 0);
    assert_eq!(RtStats::get(&io.stats.ticks), TICKS);
    assert!(rb.iter().any(|r| r.lateness_ns > 1_000_000));
    assert_same(&ra, &rb, &ea, &eb);
    if target.is_some() {
        assert!(RtStats::get(&io.stats.regulated_strides) >= 5);
    }
    (rb, eb)
}

/// A virtual clock whose every wake-up is late by a random delay up to 2 ms.
struct JitterClock {
    now: i64,
    rng: Rng,
}

impl Clock for JitterClock {
    fn now_ns(&mut self) -> Option<i64> {
        Some(self.now)
    }
    fn wait_until(&mut self, deadline_ns: i64) -> Option<i64> {
        self.now = self.now.max(deadline_ns + self.rng.delay());
        // Let the consumer keep up with the virtual time.
        std::thread::sleep(std::time::Duration::from_micros(20));
        Some(self.now)
    }
}

#[test]
fn loop_thread_with_an_injected_jittery_clock_matches_the_reference() {
    let (ra, ea) = reference();
    let p = start();
    let (core, mut io) = rt_pair(p, p.speed, RATE_HZ, caps()).expect("core");
    let clock = JitterClock {
        now: 0,
        rng: Rng(42),
    };
    let (thread, warnings) =
        RtThread::spawn(core, clock, RtOptions::default(), None).expect("spawn");
    assert!(warnings.is_empty());
    let mut rb = Vec::new();
    let mut eb: VecDeque<EventRecord> = VecDeque::new();
    let t_end = std::time::Instant::now() + std::time::Duration::from_secs(60);
    while (rb.len() as u64) < TICKS && std::time::Instant::now() < t_end {
        while let Ok(r) = io.samples.pop() {
            rb.push(r);
        }
        while let Ok(e) = io.events.pop() {
            eb.push_back(e);
        }
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    let core = thread.join().expect("loop thread ended cleanly");
    assert!(core.next_tick() >= TICKS);
    rb.truncate(TICKS as usize);
    let t_last = rb.last().map(|r| r.sample.t).unwrap_or(0.0);
    let eb: Vec<_> = eb.into_iter().filter(|e| e.event.t <= t_last).collect();
    assert_same(&ra, &rb, &ea, &eb);
}
