//! The stride-to-stride heading controller on the 3-D simulator: it holds a straight line (the
//! neutral heading does not drift), recovers the held heading after a lateral push, follows a
//! commanded yaw rate of 0.5 rad/s at 5.0 m/s (radius 10 m) on a circle and closes a figure-8.

use quartic_gait::analysis::spatial::heading::DEFAULT_GAIN;
use quartic_gait::analysis::spatial::{FRICTION_COEFFICIENT, HeadingController};
use quartic_gait::integrate::Tolerance;
use quartic_gait::math::Vec3;
use quartic_gait::model::running::RunningParams;
use quartic_gait::model::running::spatial::{LegPlacement, heading};
use quartic_gait::sim::{SpatialApex, SpatialSim, wrap_angle};

/// An apex of a controlled run: time, position, unwrapped heading, speed, steering φ, clipped.
#[derive(Clone, Copy, Debug)]
struct Step {
    t: f64,
    p: Vec3,
    psi: f64,
    speed: f64,
    phi: f64,
}

/// Runs the template from the straight gait at `speed` heading `psi0` under the controller for
/// `strides` strides; `before(k, t, ctl, sim)` runs at each apex before the controller acts
/// (yaw-rate commands, pushes).
fn run(
    speed: f64,
    psi0: f64,
    strides: usize,
    gain: f64,
    mut before: impl FnMut(usize, f64, &mut HeadingController, &mut SpatialSim),
) -> (Vec<Step>, HeadingController) {
    let m = RunningParams::marathon();
    let mut ctl = HeadingController::new(&m, speed, FRICTION_COEFFICIENT, psi0, 0.0)
        .unwrap()
        .with_gain(gain)
        .unwrap();
    let g0 = quartic_gait::analysis::spatial::turning_gait(&m, speed, 0.0, None).unwrap();
    let params = m.with_amplitude(g0.amplitude).unwrap();
    let mut sim = SpatialSim::at_apex(
        params,
        LegPlacement::VBLA,
        0.0,
        Vec3::new(0.0, 0.0, g0.apex_height),
        Vec3::new(speed * psi0.cos(), speed * psi0.sin(), 0.0),
        Tolerance::DEFAULT,
    )
    .unwrap();
    let mut out = Vec::with_capacity(strides + 1);
    let mut psi = psi0;
    let mut apex = sim.apex_state();
    for k in 0..=strides {
        before(k, apex.t, &mut ctl, &mut sim);
        // The heading after whatever `before` did (a push changes it at the apex).
        let h = heading(&Vec3::new(sim.state()[3], sim.state()[4], 0.0));
        psi += wrap_angle(h - psi);
        let cmd = ctl.steering(psi, apex.t);
        out.push(Step {
            t: apex.t,
            p: Vec3::new(apex.x[0], apex.x[1], apex.x[2]),
            psi,
            speed: apex.speed(),
            phi: cmd.steering,
        });
        if k == strides {
            break;
        }
        sim.set_placement(LegPlacement::Vbla {
            steering: cmd.steering,
        })
        .unwrap();
        sim.schedule_params(m.with_amplitude(cmd.amplitude).unwrap())
            .unwrap();
        apex = next(&mut sim);
    }
    (out, ctl)
}

fn next(sim: &mut SpatialSim) -> SpatialApex {
    sim.next_apex(&mut ()).unwrap()
}

/// Least-squares circle through points (Kåsa): centre and radius.
fn fit_circle(points: &[Vec3]) -> (f64, f64, f64) {
    // Minimise Σ(x² + y² + D·x + E·y + F)², linear in (D, E, F).
    let mut a = nalgebra::Matrix3::<f64>::zeros();
    let mut b = nalgebra::Vector3::<f64>::zeros();
    for p in points {
        let row = nalgebra::Vector3::new(p.x, p.y, 1.0);
        let rhs = -(p.x * p.x + p.y * p.y);
        a += row * row.transpose();
        b += row * rhs;
    }
    let s = a.lu().solve(&b).unwrap();
    let (cx, cy) = (-s[0] / 2.0, -s[1] / 2.0);
    (cx, cy, (cx * cx + cy * cy - s[2]).sqrt())
}

#[test]
fn holds_a_straight_line_for_100_strides() {
    let psi0 = 0.3;
    let (steps, ctl) = run(5.46, psi0, 100, DEFAULT_GAIN, |_, _, _, _| {});
    let worst = steps
        .iter()
        .map(|s| (s.psi - psi0).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "heading drifted by {worst:e} rad");
    assert_eq!(ctl.clipped_count(), 0);
    println!("straight: largest heading error over 100 strides {worst:.2e} rad");
}

#[test]
fn recovers_the_held_heading_after_a_lateral_push() {
    let m = RunningParams::marathon();
    let kick = 15.0 / m.mass; // 15 N·s on 55.17 kg
    let (steps, _) = run(5.46, 0.0, 40, DEFAULT_GAIN, |k, _, _, sim| {
        if k == 10 {
            sim.push(Vec3::new(0.0, kick, 0.0)).unwrap();
        }
    });
    let err = |k: usize| steps[k].psi.to_degrees().abs();
    println!(
        "push: heading error at the push {:.3}°, then {:?}",
        err(10),
        (11..20)
            .map(|k| format!("{:.2e}", err(k)))
            .collect::<Vec<_>>()
    );
    assert!(err(10) > 2.5, "the push turned the heading by {}°", err(10));
    for k in 25..=40 {
        assert!(err(k) < 5.0, "stride {k}: {}°", err(k));
    }
    // The default gain 0.7 leaves 0.3 of the error per stride: below 0.1° four strides on.
    assert!(err(14) < 0.1, "{}", err(14));
}

#[test]
fn follows_a_yaw_rate_on_a_circle() {
    let (v, w) = (5.0, 0.5);
    let (steps, ctl) = run(v, 0.0, 200, DEFAULT_GAIN, |k, t, ctl, _| {
        if k == 0 {
            ctl.command(w, t).unwrap();
        }
    });
    assert!(ctl.max_yaw_rate() > w, "limit {}", ctl.max_yaw_rate());
    // Skip the entry transient: from stride 10 on.
    let s = &steps[10..];
    let (a, b) = (s[0], s[s.len() - 1]);
    let mean_rate = (b.psi - a.psi) / (b.t - a.t);
    let pts: Vec<Vec3> = s.iter().map(|s| s.p).collect();
    let (_, _, radius) = fit_circle(&pts);
    let mean_speed = s.iter().map(|s| s.speed).sum::<f64>() / s.len() as f64;
    println!(
        "circle: mean yaw rate {mean_rate:.5} rad/s over {:.1} s, radius {radius:.4} m, mean apex speed {mean_speed:.4} m/s, φ {:.4} rad, clipped {}",
        b.t - a.t,
        s[s.len() / 2].phi,
        ctl.clipped_count()
    );
    assert!(
        b.psi - a.psi > 2.0 * std::f64::consts::TAU,
        "less than two circles"
    );
    assert!((mean_rate - w).abs() < 0.02 * w, "yaw rate {mean_rate}");
    assert!((radius - v / w).abs() < 0.05 * v / w, "radius {radius}");
}

#[test]
fn the_deadbeat_gain_diverges_on_the_10_m_circle() {
    // g = 1 feeds each stride's heading error back into φ at once; near the limit of the stable
    // turns that couples with the sagittal period-2 mode and the apex falls below the foot
    // clearance (NeverTouchesDown, after about 15 s): why the default gain is 0.7.
    let r = std::panic::catch_unwind(|| {
        run(5.0, 0.0, 200, 1.0, |k, t, ctl, _| {
            if k == 0 {
                ctl.command(0.5, t).unwrap();
            }
        })
    });
    assert!(r.is_err(), "the deadbeat gain held the 10 m circle");
}

#[test]
fn a_figure_8_ends_near_its_start() {
    let (v, w) = (5.0, 0.5);
    let half = std::f64::consts::TAU / w;
    let mut switched = false;
    let (steps, ctl) = run(v, 0.0, 300, DEFAULT_GAIN, |k, t, ctl, _| {
        if k == 0 {
            ctl.command(w, t).unwrap();
        } else if !switched && t >= half {
            // The command switches exactly at t = 2π/ψ̇_c (not at the apex after it).
            ctl.command(-w, half).unwrap();
            switched = true;
        }
    });
    let t_end = 2.0 * half;
    let k = steps
        .iter()
        .position(|s| s.t >= t_end)
        .expect("ran past the figure-8");
    let (a, b) = (steps[k - 1], steps[k]);
    let s = (t_end - a.t) / (b.t - a.t);
    let end = a.p + (b.p - a.p) * s;
    let miss = (end - steps[0].p).xy().norm();
    println!(
        "figure-8: {:.2} m from the start after {t_end:.2} s (heading {:.4} rad), clipped {}",
        miss,
        a.psi + (b.psi - a.psi) * s,
        ctl.clipped_count()
    );
    assert!(miss < 3.0, "ended {miss} m from the start");
}

#[test]
fn bad_input_is_refused_or_made_harmless() {
    use quartic_gait::analysis::spatial::{SteeringError, steering_curve, turning_gait};
    let m = RunningParams::marathon();
    assert!(matches!(
        turning_gait(&m, f64::NAN, 0.1, None),
        Err(SteeringError::InvalidSpeed(_))
    ));
    assert!(matches!(
        turning_gait(&m, 5.0, f64::INFINITY, None),
        Err(SteeringError::InvalidSteering(_))
    ));
    assert!(matches!(
        steering_curve(&m, 5.0, 1, FRICTION_COEFFICIENT),
        Err(SteeringError::TooFewPoints(1))
    ));
    assert!(matches!(
        steering_curve(&m, 5.0, 3, -0.1),
        Err(SteeringError::InvalidFriction(_))
    ));
    assert!(matches!(
        HeadingController::new(&m, 5.0, FRICTION_COEFFICIENT, f64::NAN, 0.0),
        Err(SteeringError::InvalidHeading { .. })
    ));
    let ctl = HeadingController::new(&m, 5.0, FRICTION_COEFFICIENT, 0.0, 0.0).unwrap();
    assert!(ctl.with_gain(0.0).is_err() && ctl.with_gain(1.5).is_err());
    assert!(ctl.with_limits(0.0, 1.0).is_err() && ctl.with_limits(0.1, f64::NAN).is_err());
    let mut ctl = ctl;
    assert!(matches!(
        ctl.command(f64::NAN, 1.0),
        Err(SteeringError::InvalidYawRate(_))
    ));
    // A non-finite measured heading steers straight, with the straight gait's δ.
    let cmd = ctl.steering(f64::NAN, 1.0);
    assert_eq!(cmd.steering, 0.0);
    assert!(cmd.amplitude.is_finite() && !cmd.clipped);
    // A command beyond the limit is followed at the limit and counted as clipped.
    ctl.command(2.0 * ctl.max_yaw_rate(), 1.0).unwrap();
    let cmd = ctl.steering(0.0, 30.0);
    assert!(cmd.clipped && cmd.steering.abs() <= ctl.limit().gait.steering);
    assert_eq!(ctl.clipped_count(), 1);
}
