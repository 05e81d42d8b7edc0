//! Feedback from a robot, in the loop without DDS: a "robot" (the running model itself, losing
//! a fixed forward speed at every touchdown, as a rigid body loses energy in the foot impact)
//! runs on the template's δ and feeds its measured centre-of-mass state back to the loop.
//!
//! - `feedback: none`: the template regulates its own apex speed to the command, and the lossy
//!   robot settles well below it (the reason feedback exists);
//! - `feedback: speed`: the regulator acts on the robot's measured apex, and with the integral
//!   term the robot's apex speed settles within 1 % of the command;
//! - `feedback: resync`: the template restarts from every measured apex (a RESYNC event, made
//!   only in the template's flight), so its apexes are the robot's;
//! - no measured state for 50 ms: the feedback goes stale, the template runs free, and comes
//!   back when the states do;
//! - none of it allocates on the loop: a counting allocator sees no allocation in the loop's
//!   ticks (measured states, apexes, δ, resyncs) after the first stride.

mod common;

use quartic_gait::analysis::regulation::SpeedController;
use quartic_gait::integrate::Tolerance;
use quartic_gait::math::Vec2;
use quartic_gait::model::running::RunningParams;
use quartic_gait::rt::{
    EventRecord, FeedbackMode, FeedbackSettings, MeasuredState, ResetPoint, RtCore, RtIo, RtStats,
    Target, TickRecord, rt_pair,
};
use quartic_gait::sim::{EventKind, Phase, RunningSim};

// Counts per thread: only the thread under test counts.
#[global_allocator]
static GLOBAL: common::alloc::Counting = common::alloc::Counting;

const RATE: f64 = 1000.0;
/// Forward speed the robot loses at each touchdown (m/s): about 1 % of the speed, the order of
/// a 1–2 kg unsprung foot's impact on a 55 kg runner.
const IMPACT_LOSS: f64 = 0.05;
const COMMAND: f64 = 5.3;

/// The marathon gait with ε = 30 m⁻²: enough authority of δ over the stride energy to make up
/// for the robot's impact loss within a few strides (at ε = 5 the apex-speed multiplier is 0.96).
fn model() -> RunningParams {
    RunningParams {
        energy_regulation: 30.0,
        ..RunningParams::marathon()
    }
}

/// The lossy robot: the same point mass on the template's δ, latched at its own touchdown (as an
/// anchored robot does: the template's δ must not change inside the robot's stance).
struct Robot {
    sim: RunningSim,
    apexes: Vec<(f64, f64)>,
    touchdowns: Vec<f64>,
}

impl Robot {
    fn new(start: &ResetPoint) -> Self {
        let sim = RunningSim::at_apex(
            start.params,
            0.0,
            start.speed,
            start.height,
            Tolerance::DEFAULT,
        )
        .expect("robot");
        Self {
            sim,
            apexes: Vec::new(),
            touchdowns: Vec::new(),
        }
    }

    /// Advances to `t` with δ = `delta` for its next stance; returns its measured state at t.
    fn step(&mut self, t: f64, delta: f64) -> MeasuredState {
        if self.sim.phase() == Phase::Flight && self.sim.params().amplitude != delta {
            let p = self.sim.params().with_amplitude(delta).expect("δ");
            self.sim.set_params_in_flight(p).expect("δ in flight");
        }
        while self.sim.t() < t {
            let Some(e) = self.sim.next_event(t).expect("robot runs") else {
                continue;
            };
            match e.kind {
                EventKind::Touchdown => {
                    self.touchdowns.push(e.t);
                    self.sim.push(Vec2::new(-IMPACT_LOSS, 0.0)).expect("impact")
                }
                EventKind::Apex => self.apexes.push((e.t, e.x[1])),
                EventKind::Fall => panic!("the robot fell at t = {}", e.t),
                _ => {}
            }
        }
        let x = self.sim.state();
        MeasuredState {
            t: self.sim.t(),
            x: x[0],
            y: 0.0,
            xdot: x[1],
            ydot: 0.0,
            z: x[2],
            zdot: x[3],
        }
    }
}

struct Run {
    ticks: Vec<TickRecord>,
    events: Vec<EventRecord>,
    robot: Robot,
    /// Allocations inside the loop's ticks after the first second.
    loop_allocations: usize,
}

/// `seconds` of the loop under `mode`, commanded to [`COMMAND`]; the robot is fed back unless
/// `silent(t)`.
fn run(mode: FeedbackMode, seconds: f64, silent: impl Fn(f64) -> bool) -> (Run, RtCore, RtIo) {
    run_with(mode, seconds, silent, 0.0, None)
}

/// [`run`] with the slew limit `max_amplitude_step` and, if given, a new command `(t, v)`.
fn run_with(
    mode: FeedbackMode,
    seconds: f64,
    silent: impl Fn(f64) -> bool,
    max_amplitude_step: f64,
    mut step: Option<(f64, f64)>,
) -> (Run, RtCore, RtIo) {
    let m = model();
    let start = ResetPoint::limit_cycle(m).expect("limit cycle");
    let (mut core, mut io) = rt_pair(start, start.speed, RATE, Default::default()).expect("core");
    let ctl = SpeedController::new(&m, COMMAND).expect("reachable");
    let mut target = Target::regulated(ctl);
    target.feedback = FeedbackSettings {
        mode,
        integral_gain: 0.3,
        max_amplitude_step,
    };
    io.targets.write(target);
    let mut robot = Robot::new(&start);
    let mut ticks = Vec::new();
    let mut events = Vec::new();
    let mut delta = start.params.amplitude;
    let mut loop_allocations = 0;
    for k in 0..(seconds * RATE) as u64 {
        let before = common::alloc::allocations();
        core.run_due(core.deadline_ns(k));
        if core.tick_time(k) > 1.0 {
            loop_allocations += common::alloc::allocations() - before;
        }
        while let Ok(r) = io.samples.pop() {
            delta = r.robot_amplitude;
            ticks.push(r);
        }
        while let Ok(e) = io.events.pop() {
            assert!(e.fault.is_none(), "fault {:?} at {}", e.fault, e.event.t);
            events.push(e);
        }
        let t = core.tick_time(k);
        if let Some((ts, v)) = step
            && t >= ts
        {
            let mut next = Target::regulated(SpeedController::new(&m, v).expect("reachable"));
            next.feedback = target.feedback;
            io.targets.write(next);
            step = None;
        }
        let s = robot.step(t, delta);
        if !silent(t) {
            io.measured.push(s).expect("queue has room");
        }
    }
    (
        Run {
            ticks,
            events,
            robot,
            loop_allocations,
        },
        core,
        io,
    )
}

/// Mean |v − COMMAND|/COMMAND over the robot's apexes after `t0`.
fn robot_error_after(r: &Run, t0: f64) -> f64 {
    let late: Vec<f64> = r
        .robot
        .apexes
        .iter()
        .filter(|(t, _)| *t > t0)
        .map(|(_, v)| (v - COMMAND) / COMMAND)
        .collect();
    assert!(late.len() > 10, "{} apexes after {t0} s", late.len());
    late.iter().sum::<f64>() / late.len() as f64
}

#[test]
fn without_feedback_the_lossy_robot_settles_below_the_command() {
    let (r, core, _) = run(FeedbackMode::None, 20.0, |_| false);
    let err = robot_error_after(&r, 10.0);
    println!(
        "feedback none: robot's mean apex-speed error {:.2} %",
        100.0 * err
    );
    assert!(err < -0.01, "the robot keeps up without feedback: {err}");
    // The template itself runs at the command: it regulates its own apex.
    let apexes: Vec<f64> = r
        .events
        .iter()
        .filter(|e| e.event.kind == EventKind::Apex && e.event.t > 10.0)
        .map(|e| e.event.x[3])
        .collect();
    let worst = apexes
        .iter()
        .map(|v| (v - COMMAND).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-3 * COMMAND, "template apex off by {worst}");
    // Measured apexes are still found and reported.
    assert!(RtStats::get(&core.stats().measured_apexes) > 40);
}

#[test]
fn speed_feedback_brings_the_robot_to_the_command() {
    let (r, core, _) = run(FeedbackMode::Speed, 20.0, |_| false);
    let err = robot_error_after(&r, 10.0);
    println!(
        "feedback speed: robot's mean apex-speed error {:.3} %",
        100.0 * err
    );
    assert!(err.abs() < 0.01, "robot error {err}");
    // The last 10 robot apexes: every one within 1 %.
    for (t, v) in r.robot.apexes.iter().rev().take(10) {
        assert!((v - COMMAND).abs() < 0.01 * COMMAND, "apex at {t}: {v}");
    }
    // δ for the robot's stance is published at its measured apex (within the detection delay
    // of a sample or two) and held to its touchdown, whatever the template's phase.
    let at = |t: f64| {
        r.ticks
            .iter()
            .find(|k| k.sample.t >= t)
            .map(|k| k.robot_amplitude)
            .expect("a tick")
    };
    let mut checked = 0;
    for &(ta, _) in r.robot.apexes.iter().filter(|(t, _)| *t > 2.0) {
        let Some(&td) = r.robot.touchdowns.iter().find(|&&td| td > ta) else {
            continue;
        };
        assert_eq!(
            at(ta + 0.003),
            at(td - 0.001),
            "δ changed between apex {ta} and touchdown {td}"
        );
        checked += 1;
    }
    assert!(checked > 40, "{checked}");
    let st = core.stats();
    assert_eq!(RtStats::get(&st.feedback_live), 1);
    assert_eq!(RtStats::get(&st.feedback_stale), 0);
    assert!(RtStats::get(&st.regulated_strides) > 40);
    // The measured apex speed reported is the robot's own, to the detector's interpolation.
    let (_, v_last) = *r.robot.apexes.last().unwrap();
    let reported = RtStats::get_f64(&st.measured_apex_speed);
    assert!((reported - v_last).abs() < 1e-3, "{reported} vs {v_last}");
    assert!(
        r.ticks
            .iter()
            .all(|t| t.sample.x.iter().all(|v| v.is_finite()))
    );
}

#[test]
fn the_slew_limit_bounds_the_robots_delta_from_stride_to_stride() {
    // A 5.3 → 4.6 m/s step at 8 s: unlimited, δ(robot) jumps by more than half of δ(4.6) in one
    // stride; with the limit r = 0.25 no stride changes it by more than r·δ(v_c), and the robot
    // still settles within 1 % of the new command.
    const NEW: f64 = 4.6;
    let d_ff = SpeedController::new(&model(), NEW)
        .expect("reachable")
        .gait()
        .params
        .amplitude;
    let d53 = SpeedController::new(&model(), COMMAND)
        .expect("reachable")
        .gait()
        .params
        .amplitude;
    // (time, change) at every change of the published δ(robot).
    let changes = |r: &Run| -> Vec<(f64, f64)> {
        r.ticks
            .windows(2)
            .filter(|w| w[1].robot_amplitude != w[0].robot_amplitude)
            .map(|w| {
                (
                    w[1].sample.t,
                    (w[1].robot_amplitude - w[0].robot_amplitude).abs(),
                )
            })
            .collect()
    };
    let largest = |c: &[(f64, f64)], after: f64| {
        c.iter()
            .filter(|(t, _)| *t > after)
            .map(|(_, d)| *d)
            .fold(0.0, f64::max)
    };
    let (free, _, _) = run_with(FeedbackMode::Speed, 20.0, |_| false, 0.0, Some((8.0, NEW)));
    let (slew, core, _) = run_with(FeedbackMode::Speed, 20.0, |_| false, 0.25, Some((8.0, NEW)));
    let (free, slew_c) = (changes(&free), changes(&slew));
    println!(
        "largest δ change per stride after the step: {:.3} δ(4.6) unlimited, {:.3} δ(4.6) with r = 0.25",
        largest(&free, 8.0) / d_ff,
        largest(&slew_c, 8.0) / d_ff
    );
    assert!(largest(&free, 8.0) > 0.5 * d_ff);
    // The limit counts in the δ(v_c) of the command in force: δ(4.6) after the step, δ(5.3)
    // before it.
    assert!(largest(&slew_c, 8.0) <= 0.25 * d_ff + 1e-12);
    assert!(largest(&slew_c, 0.0) <= 0.25 * d53 + 1e-12);
    let late: Vec<f64> = slew
        .robot
        .apexes
        .iter()
        .filter(|(t, _)| *t > 16.0)
        .map(|(_, v)| *v)
        .collect();
    assert!(late.len() > 5);
    for v in late {
        assert!((v - NEW).abs() < 0.01 * NEW, "{v}");
    }
    assert_eq!(slew.loop_allocations, 0);
    assert!(RtStats::get(&core.stats().regulated_strides) > 40);
}

#[test]
fn resync_restarts_the_template_at_each_measured_apex_in_its_flight() {
    let (r, core, _) = run(FeedbackMode::Resync, 10.0, |_| false);
    assert_eq!(r.loop_allocations, 0, "allocations in the loop's ticks");
    let resyncs: Vec<&EventRecord> = r.events.iter().filter(|e| e.resync.is_some()).collect();
    let n = RtStats::get(&core.stats().resyncs) as usize;
    assert_eq!(resyncs.len(), n);
    assert!(
        n + 2 >= r.robot.apexes.len() && n > 20,
        "{n} resyncs, {} robot apexes",
        r.robot.apexes.len()
    );
    for e in &resyncs {
        // The event is the robot's apex: its time and state.
        let (t, v) = r
            .robot
            .apexes
            .iter()
            .copied()
            .min_by(|a, b| (a.0 - e.event.t).abs().total_cmp(&(b.0 - e.event.t).abs()))
            .unwrap();
        assert!(
            (e.event.t - t).abs() < 1e-3,
            "resync at {} vs apex {t}",
            e.event.t
        );
        assert!((e.event.x[3] - v).abs() < 1e-3);
        // Made in the template's flight: the tick before it was a flight tick.
        let before = r
            .ticks
            .iter()
            .rev()
            .find(|k| k.sample.t < e.event.t)
            .expect("a tick before");
        assert_eq!(
            before.sample.phase,
            Phase::Flight,
            "resync at {}",
            e.event.t
        );
        // After the first stride the template is the robot but for its impact loss.
        let c = e.resync.unwrap();
        if e.event.t > 2.0 {
            assert!(c.position.norm() < 0.05, "{:?}", c);
            assert!(c.velocity.norm() < 2.0 * IMPACT_LOSS, "{:?}", c);
        }
    }
    // The leg force never jumps: between consecutive stance ticks it changes by at most what
    // the stance dynamics give in 1 ms (peak ≈ 2 kN over ≈ 90 ms).
    for w in r.ticks.windows(2) {
        if w[0].sample.phase == Phase::Stance && w[1].sample.phase == Phase::Stance {
            let df = (w[1].sample.force - w[0].sample.force).norm();
            assert!(df < 200.0, "force jump {df} N at {}", w[1].sample.t);
        }
    }
}

#[test]
fn stale_feedback_lets_the_template_run_free_until_states_return() {
    let silent = |t: f64| (8.0..12.0).contains(&t);
    let (r, core, _) = run(FeedbackMode::Speed, 20.0, silent);
    let st = core.stats();
    assert_eq!(RtStats::get(&st.feedback_stale), 1);
    assert_eq!(RtStats::get(&st.feedback_live), 1);
    // While silent, the template regulates its own apex to the command.
    let own: Vec<f64> = r
        .events
        .iter()
        .filter(|e| e.event.kind == EventKind::Apex && (9.0..12.0).contains(&e.event.t))
        .map(|e| e.event.x[3])
        .collect();
    assert!(!own.is_empty());
    for v in own {
        assert!((v - COMMAND).abs() < 2e-3 * COMMAND, "template apex {v}");
    }
    // Back on feedback, the robot is at the command again.
    let err = robot_error_after(&r, 16.0);
    assert!(err.abs() < 0.01, "{err}");
}
