//! Speed regulation in the loop, without DDS: a `cmd_vel` step hands a [`SpeedController`] to
//! the loop, which sets δ at every apex. The apex speed moves monotonically to the new target
//! without overshoot and settles within a bounded number of strides (ε = 5: limited by the
//! physics, as `tests/speed_regulation.rs` shows; ε = 50: within 6 strides); the loop's apexes
//! are the library's closed-loop strides; turning regulation off fixes δ again.

use quartic_gait::analysis::regulation::SpeedController;
use quartic_gait::integrate::Tolerance;
use quartic_gait::model::running::RunningParams;
use quartic_gait::rt::{
    Capacities, EventRecord, ResetPoint, RtCore, RtIo, RtStats, Target, rt_pair,
};
use quartic_gait::sim::EventKind;

const RATE: f64 = 1000.0;

fn model(eps: f64) -> RunningParams {
    RunningParams {
        energy_regulation: eps,
        ..RunningParams::marathon()
    }
}

/// A loop running the regulated `from` cycle of `m`, then commanded to `to`; returns the loop,
/// its I/O ends and the new controller.
fn stepped_from(m: RunningParams, from: f64, to: f64) -> (RtCore, RtIo, SpeedController) {
    let ctl = SpeedController::new(&m, from).expect("start speed reachable");
    let start = ResetPoint::of_controller(&ctl);
    let caps = Capacities {
        samples: 64,
        events: 4096,
        ..Capacities::default()
    };
    let (core, mut io) = rt_pair(start, from, RATE, caps).expect("core");
    let mut to_ctl = ctl;
    to_ctl.command(to).expect("target reachable");
    io.targets.write(Target::regulated(to_ctl));
    (core, io, to_ctl)
}

fn stepped(m: RunningParams, to: f64) -> (RtCore, RtIo, SpeedController) {
    stepped_from(m, 5.55, to)
}

/// Runs `seconds` of ticks; returns the apex events (speed, height, δ of the stride after it).
fn run(core: &mut RtCore, io: &mut RtIo, seconds: f64) -> Vec<(EventRecord, f64)> {
    let mut apexes = Vec::new();
    let mut amplitudes = Vec::new();
    let n = (seconds * RATE) as u64;
    let k0 = core.next_tick();
    let mut pending: Vec<EventRecord> = Vec::new();
    for k in k0..k0 + n {
        core.run_due(core.deadline_ns(k));
        while let Ok(s) = io.samples.pop() {
            // The δ that the stride after each apex runs with.
            for e in pending.drain(..) {
                apexes.push(e);
                amplitudes.push(s.sample.amplitude);
            }
        }
        while let Ok(e) = io.events.pop() {
            assert!(e.fault.is_none(), "fault {:?}", e.fault);
            if e.event.kind == EventKind::Apex {
                pending.push(e);
            }
        }
    }
    apexes.into_iter().zip(amplitudes).collect()
}

/// Strides until |v − target| ≤ rel·target holds for good.
fn settle(speeds: &[f64], target: f64, rel: f64) -> usize {
    speeds
        .iter()
        .rposition(|&v| (v - target).abs() > rel * target)
        .map_or(0, |i| i + 1)
}

/// A command step `from` → `to` at ε = `eps`: returns the strides to 1 %.
fn check_step(eps: f64, from: f64, to: f64, seconds: f64) -> usize {
    let (mut core, mut io, _) = stepped_from(model(eps), from, to);
    let apexes = run(&mut core, &mut io, seconds);
    let speeds: Vec<f64> = apexes.iter().map(|(e, _)| e.event.x[3]).collect();
    let deltas: Vec<f64> = apexes.iter().map(|(_, d)| *d).collect();
    let sign = (to - from).signum();
    // Overshoot: beyond the target in the direction of the step [fraction of the target].
    let overshoot = speeds
        .iter()
        .map(|v| sign * (v - to) / to)
        .fold(0.0, f64::max);
    let k1 = settle(&speeds, to, 0.01);
    eprintln!(
        "ε = {eps}: {from} → {to} m/s settles to 1 % in {k1} strides, to 0.1 % in {}, overshoot {:.3} %; speeds {:?}; δ {:?}",
        settle(&speeds, to, 1e-3),
        overshoot * 100.0,
        &speeds[..speeds.len().min(12)],
        &deltas[..deltas.len().min(12)]
    );
    assert!(speeds.len() > 10, "{} apexes", speeds.len());
    // speeds[0] is the apex the command takes effect at (the first stride ran the old cycle).
    assert!((speeds[0] - from).abs() < 1e-6);
    // A monotone approach: the speed moves towards the target at every stride until it is
    // within 1 % of it ...
    let approach = speeds
        .iter()
        .position(|&v| (v - to).abs() <= 0.01 * to)
        .expect("reaches 1 %");
    for w in speeds[..=approach].windows(2) {
        assert!(
            sign * (w[1] - w[0]) > 0.0,
            "not monotone: {} then {}",
            w[0],
            w[1]
        );
    }
    // ... then stays within 1 % (so any overshoot is under 1 %, inside the 2 % bound).
    assert!(overshoot <= 0.02, "overshoot {overshoot}");
    assert_eq!(k1, approach, "left the 1 % band after reaching it");
    let last = *speeds.last().expect("apexes");
    assert!((last - to).abs() < 1e-3 * to, "ends at {last} m/s");
    assert_eq!(
        RtStats::get(&io.stats.regulated_strides),
        speeds.len() as u64
    );
    assert_eq!(RtStats::get(&io.stats.refused_targets), 0);
    assert_eq!(RtStats::get(&io.stats.faults), 0);
    k1
}

#[test]
fn cmd_vel_step_at_the_marathon_regulation_settles_without_overshoot() {
    // ε = 5: slowing down saturates δ at its floor (1.1 α) for a few strides.
    let k1 = check_step(5.0, 5.55, 5.0, 30.0);
    assert!(k1 <= 8, "{k1} strides to 1 %");
}

#[test]
fn speeding_up_at_the_marathon_regulation_is_limited_by_the_physics() {
    // ε = 5: the quartic term adds only tens of joules per stride (tests/speed_regulation.rs),
    // so speeding up takes longer than slowing down; still monotone and bounded.
    let k1 = check_step(5.0, 5.0, 5.55, 30.0);
    assert!(k1 <= 40, "{k1} strides to 1 %");
}

#[test]
fn cmd_vel_step_at_strong_regulation_settles_in_six_strides() {
    assert!(check_step(50.0, 5.55, 5.0, 6.0) <= 6);
    assert!(check_step(50.0, 5.0, 5.55, 6.0) <= 6);
}

#[test]
fn loop_apexes_are_the_library_closed_loop_strides() {
    // The loop sets δ at the exact apex, so its strides are the controller's offline ones
    // (SpeedController::simulate on the apex map), whatever the tick grid.
    let m = model(5.0);
    let (mut core, mut io, mut ctl) = stepped(m, 5.0);
    let apexes = run(&mut core, &mut io, 5.0);
    let start = ResetPoint::of_controller(&SpeedController::new(&m, 5.55).expect("5.55"));
    let offline = ctl
        .simulate(
            start.speed,
            start.height,
            &vec![5.0; apexes.len()],
            Tolerance::DEFAULT,
        )
        .expect("offline");
    // The first stride ran the old cycle; from apex 0 on the controller sets δ: the stride
    // after loop apex i is offline stride i.
    assert!(apexes.len() >= 10);
    for (i, (v, h, d)) in offline.iter().enumerate().take(apexes.len() - 1) {
        let (e, _) = &apexes[i + 1];
        let (_, delta) = &apexes[i];
        assert!(
            (e.event.x[3] - v).abs() < 1e-7,
            "stride {i}: speed {} vs {v}",
            e.event.x[3]
        );
        assert!((e.event.x[2] - h).abs() < 1e-7, "stride {i}: height");
        assert!((delta - d).abs() < 1e-9, "stride {i}: δ {delta} vs {d}");
    }
}

#[test]
fn a_fixed_amplitude_target_turns_regulation_off() {
    let m = model(5.0);
    let (mut core, mut io, ctl) = stepped(m, 5.0);
    let regulated = run(&mut core, &mut io, 2.0);
    assert!(regulated.len() >= 4);
    // The feed-forward parameters themselves: δ must stop varying all the same.
    let p = ctl.gait().params;
    io.targets.write(Target::fixed(p, 5.0));
    let after = run(&mut core, &mut io, 3.0);
    let n = RtStats::get(&io.stats.regulated_strides);
    assert_eq!(
        n,
        regulated.len() as u64,
        "the controller ran after it was turned off"
    );
    assert!(after.len() >= 4);
    for (_, delta) in &after {
        assert_eq!(*delta, p.amplitude);
    }
}
