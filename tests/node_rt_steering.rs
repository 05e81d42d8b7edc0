//! Steering in the loop, without DDS: a target with a heading controller and a commanded yaw
//! rate makes the loop's 3-D template run a circle of the commanded radius at the commanded
//! speed; a zero command holds the heading; without a controller the template stays exactly in
//! its sagittal plane (the planar node); a side-slip turns the base frame, not the path; and the
//! loop allocates nothing while it steers.

mod common;
use common::alloc::{Counting, allocations};
use quartic_gait::analysis::regulation::SpeedController;
use quartic_gait::analysis::spatial::{FRICTION_COEFFICIENT, HeadingController};
use quartic_gait::model::running::RunningParams;
use quartic_gait::rt::{
    Capacities, EventRecord, ResetPoint, RtCore, RtIo, Target, TickRecord, TurnCommand, rt_pair,
};
use quartic_gait::sim::EventKind;

#[global_allocator]
static GLOBAL: Counting = Counting;

const RATE: f64 = 1000.0;

/// A loop on the regulated gait at `speed`, steered by a heading controller for it (or not).
fn steered(speed: f64, yaw_rate: f64, side_slip: f64, steer: bool) -> (RtCore, RtIo) {
    let p = RunningParams::marathon();
    let ctl = SpeedController::new(&p, speed).expect("speed reachable");
    let start = ResetPoint::of_controller(&ctl);
    let caps = Capacities {
        samples: 256,
        events: 8192,
        ..Capacities::default()
    };
    let (core, mut io) = rt_pair(start, speed, RATE, caps).expect("core");
    let mut target = Target::regulated(ctl);
    target.steering = TurnCommand {
        yaw_rate,
        side_slip,
        controller: steer.then(|| {
            HeadingController::new(&p, speed, FRICTION_COEFFICIENT, 0.0, 0.0).expect("controller")
        }),
    };
    io.targets.write(target);
    (core, io)
}

/// Runs `seconds` of ticks; returns every tick and the apex events.
fn run(core: &mut RtCore, io: &mut RtIo, seconds: f64) -> (Vec<TickRecord>, Vec<EventRecord>) {
    let mut ticks = Vec::new();
    let mut apexes = Vec::new();
    let k0 = core.next_tick();
    for k in k0..k0 + (seconds * RATE) as u64 {
        core.run_due(core.deadline_ns(k));
        while let Ok(s) = io.samples.pop() {
            ticks.push(s);
        }
        while let Ok(e) = io.events.pop() {
            if e.event.kind == EventKind::Apex {
                apexes.push(e);
            }
        }
    }
    (ticks, apexes)
}

/// Unwrapped headings of the apexes' velocities.
fn headings(apexes: &[EventRecord]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for e in apexes {
        let h = e.event.x[4].atan2(e.event.x[3]);
        let h = match out.last() {
            Some(&prev) => prev + quartic_gait::sim::wrap_angle(h - prev),
            None => h,
        };
        out.push(h);
    }
    out
}

/// The least-squares circle through points (x, y) (Kåsa's algebraic fit): its radius.
fn fitted_radius(points: &[(f64, f64)]) -> f64 {
    use nalgebra::{DMatrix, DVector};
    let n = points.len();
    let a = DMatrix::from_fn(n, 3, |i, j| match j {
        0 => points[i].0,
        1 => points[i].1,
        _ => 1.0,
    });
    let b = DVector::from_fn(n, |i, _| points[i].0.powi(2) + points[i].1.powi(2));
    let c = a.svd(true, true).solve(&b, 1e-12).expect("fit");
    let (cx, cy) = (c[0] / 2.0, c[1] / 2.0);
    (c[2] + cx * cx + cy * cy).sqrt()
}

#[test]
fn a_yaw_rate_command_makes_the_loop_run_its_circle() {
    // 5.0 m/s and 0.5 rad/s: a 10 m circle. After 25 strides, over one full circle (2π/0.5 s):
    // the mean yaw rate within 2 % of the command, the fitted radius within 5 % of v/ψ̇, the
    // apex speed within 2 % of 5.0 m/s.
    let (mut core, mut io) = steered(5.0, 0.5, 0.0, true);
    let (ticks, apexes) = run(&mut core, &mut io, 45.0);
    assert!(
        ticks
            .iter()
            .all(|t| t.sample.x.iter().all(|v| v.is_finite()))
    );
    let h = headings(&apexes);
    let start = 25;
    let t0 = apexes[start].event.t;
    let end = apexes
        .iter()
        .position(|e| e.event.t >= t0 + std::f64::consts::TAU / 0.5)
        .expect("a full circle after 25 strides");
    let rate = (h[end] - h[start]) / (apexes[end].event.t - t0);
    let points: Vec<(f64, f64)> = apexes[start..=end]
        .iter()
        .map(|e| (e.event.x[0], e.event.x[1]))
        .collect();
    let radius = fitted_radius(&points);
    let worst_speed = apexes[start..=end]
        .iter()
        .map(|e| (e.event.x[3].hypot(e.event.x[4]) / 5.0 - 1.0).abs())
        .fold(0.0, f64::max);
    let speeds: Vec<f64> = apexes[start..=end]
        .iter()
        .map(|e| e.event.x[3].hypot(e.event.x[4]))
        .collect();
    eprintln!("apex speeds {speeds:.4?}");
    let st = &io.stats;
    use quartic_gait::rt::RtStats;
    eprintln!(
        "faults {} refused {} steered {} clipped {}",
        RtStats::get(&st.faults),
        RtStats::get(&st.refused_targets),
        RtStats::get(&st.steered_strides),
        RtStats::get(&st.steering_clipped)
    );
    eprintln!(
        "yaw rate {rate:.5} rad/s, radius {radius:.3} m, worst speed error {:.3} %, {} strides",
        worst_speed * 100.0,
        end - start
    );
    assert!((rate / 0.5 - 1.0).abs() < 0.02, "yaw rate {rate}");
    assert!((radius / 10.0 - 1.0).abs() < 0.05, "radius {radius}");
    assert!(worst_speed < 0.02, "speed error {worst_speed}");
    // The published steering: the yaw rate as commanded, the base heading the velocity's.
    let last = ticks.last().unwrap();
    assert_eq!(last.steering.yaw_rate, 0.5);
    assert!((last.steering.heading - last.sample.heading).abs() < 1e-12);
}

#[test]
fn a_zero_command_holds_the_heading_and_a_new_one_continues_from_it() {
    // 100 strides with ψ̇ = 0: the heading stays at the start's to 1e-9 rad. Then a turn left of
    // 0.3 rad/s for 5 s and 0 again: the heading reaches the loop's reference (ψ_ref, whose rate
    // ramps at the controller's yaw acceleration) within 5° in 15 strides, and holds it to
    // 0.01 rad.
    let (mut core, mut io) = steered(5.46, 0.0, 0.0, true);
    let (_, apexes) = run(&mut core, &mut io, 36.0);
    let h = headings(&apexes);
    assert!(h.len() >= 100);
    let drift = h.iter().map(|x| x.abs()).fold(0.0, f64::max);
    assert!(drift < 1e-9, "heading drift {drift:e} rad");
    let p = RunningParams::marathon();
    let hc = HeadingController::new(&p, 5.46, FRICTION_COEFFICIENT, 0.0, 0.0).unwrap();
    let ctl = SpeedController::new(&p, 5.46).unwrap();
    let mut turn = Target::regulated(ctl);
    turn.steering = TurnCommand {
        yaw_rate: 0.3,
        side_slip: 0.0,
        controller: Some(hc),
    };
    io.targets.write(turn);
    run(&mut core, &mut io, 5.0);
    turn.steering.yaw_rate = 0.0;
    io.targets.write(turn);
    let (ticks, apexes) = run(&mut core, &mut io, 10.0);
    let reference = ticks.last().unwrap().steering.reference;
    // The ramps up and down at the same yaw acceleration cancel: ψ_ref = 0.3 rad/s · 5 s.
    assert!((reference - 1.5).abs() < 1e-9, "ψ_ref = {reference}");
    let h = headings(&apexes);
    let settled = h
        .iter()
        .position(|x| (x - reference).abs() < 5f64.to_radians());
    eprintln!(
        "ψ_ref {reference}; heading after the turn: {:?}",
        &h[..h.len().min(8)]
    );
    assert!(
        settled.is_some_and(|k| k <= 15),
        "settled at stride {settled:?}"
    );
    assert!(
        (h[h.len() - 1] - reference).abs() < 0.01,
        "holds {}",
        h[h.len() - 1]
    );
}

#[test]
fn without_a_heading_controller_the_template_stays_in_its_plane() {
    // The planar node: no lateral position, velocity or force in any sample, exactly.
    let (mut core, mut io) = steered(5.46, 0.0, 0.0, false);
    let (ticks, apexes) = run(&mut core, &mut io, 5.0);
    assert!(apexes.len() > 10);
    for t in &ticks {
        let s = &t.sample;
        assert_eq!((s.x[1], s.x[4], s.foot.y, s.force.y), (0.0, 0.0, 0.0, 0.0));
        assert_eq!((s.heading, s.steering, t.steering.heading), (0.0, 0.0, 0.0));
    }
}

#[test]
fn a_side_slip_turns_the_path_and_keeps_the_base() {
    // linear.y = 0.2·linear.x at 5 m/s: β = atan 0.2, the travel direction the base heading (0)
    // plus β.
    // The path turns to β and the base heading stays 0; in the base frame the velocity is
    // (v cos β, v sin β) (com_odom's twist), and its orientation is the base's yaw.
    let beta = 0.2f64.atan();
    let (mut core, mut io) = steered(5.0, 0.0, beta, true);
    let (ticks, apexes) = run(&mut core, &mut io, 10.0);
    let h = headings(&apexes);
    let last_h = h[h.len() - 1];
    eprintln!(
        "reference {} faults {}",
        ticks.last().unwrap().steering.reference,
        quartic_gait::rt::RtStats::get(&io.stats.faults)
    );
    assert!((last_h - beta).abs() < 1e-6, "path heading {h:?}");
    let last = ticks.last().unwrap();
    assert!(
        last.steering.heading.abs() < 1e-6,
        "{}",
        last.steering.heading
    );
    assert_eq!(last.steering.side_slip, beta);
    let stamp = quartic_gait::ros::msg::builtin_interfaces::Time::default();
    let (_, odom, state) =
        quartic_gait::telemetry::convert::tick_messages(last, stamp, "odom").expect("finite");
    let v = odom.twist.twist.linear;
    let speed = last.sample.x[3].hypot(last.sample.x[4]);
    let (s, c) = (beta - last.steering.heading).sin_cos();
    assert!(
        (v.x - speed * c).abs() < 1e-9 && (v.y - speed * s).abs() < 1e-9,
        "{v:?}"
    );
    let q = odom.pose.pose.orientation;
    assert!((2.0 * q.z.atan2(q.w) - last.steering.heading).abs() < 1e-12);
    assert!(state.heading == last.steering.heading && state.side_slip == beta);
}

#[test]
fn the_loop_allocates_nothing_while_it_steers() {
    // Built and handed over before counting; then 20 s of a turning, regulated loop.
    let (mut core, mut io) = steered(5.0, 0.5, 0.0, true);
    let before = allocations();
    for k in 0..20_000 {
        core.run_due(core.deadline_ns(k));
        while io.samples.pop().is_ok() {}
        while io.events.pop().is_ok() {}
    }
    assert_eq!(
        allocations() - before,
        0,
        "allocations in the steering loop"
    );
    assert!(quartic_gait::rt::RtStats::get(&io.stats.steered_strides) > 50);
}
