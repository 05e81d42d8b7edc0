//! Speed regulation by δ: Table III's last column (δ ≈ 0.1247 m for 5.55 m/s), the sensitivity
//! d(ẋ*)/dδ from the variational equations against a finite difference of the fixed point, and
//! the stride-to-stride controller against open-loop convergence.

mod common;
use common::assert_rel;
use quartic_gait::analysis::fixed_point;
use quartic_gait::analysis::regulation::{RegulationError, SpeedController, amplitude_for_speed};
use quartic_gait::integrate::Tolerance;
use quartic_gait::model::running::RunningParams;

#[test]
fn table_iii_speed_regulated_column() {
    let g = amplitude_for_speed(&RunningParams::marathon(), 5.55).unwrap();
    let (x, m) = (g.cycle.fixed_point, g.cycle.metrics);
    assert!((x[1] - 5.55).abs() < 1e-8, "regulated speed {}", x[1]);
    let tol = 5e-3;
    assert_rel("δ [m]", g.params.amplitude, 0.1247, tol);
    assert_rel("t_c [ms]", m.contact_time * 1e3, 175.0, tol);
    assert_rel("DF", m.duty_factor, 0.249, tol);
    assert_rel("f_max [N]", m.peak_force, 1768.5, tol);
    assert_rel("α_o [deg]", m.touchdown_angle_deg, 61.9, tol);
    assert_rel("v_y [m/s]", m.touchdown_vy, -0.868, tol);
    assert_rel("Δℓ [cm]", m.max_compression * 100.0, 17.68, tol);
}

#[test]
fn speed_sensitivity_matches_a_finite_difference_of_the_fixed_point() {
    let g = amplitude_for_speed(&RunningParams::marathon(), 5.55).unwrap();
    let h = 1e-5;
    let v = |d: f64| {
        fixed_point(g.params.with_amplitude(d).unwrap(), None)
            .unwrap()
            .fixed_point[1]
    };
    let fd = (v(g.params.amplitude + h) - v(g.params.amplitude - h)) / (2.0 * h);
    assert!(
        (g.sensitivity[0] / fd - 1.0).abs() < 1e-4,
        "variational {} vs fd {fd}",
        g.sensitivity[0]
    );
}

#[test]
fn unreachable_speed_is_a_clear_error() {
    let e = amplitude_for_speed(&RunningParams::marathon(), 40.0).unwrap_err();
    assert!(matches!(e, RegulationError::OutOfReach { .. }), "{e}");
    assert!(e.to_string().contains("out of reach"));
    assert!(matches!(
        amplitude_for_speed(&RunningParams::marathon(), f64::NAN),
        Err(RegulationError::InvalidTarget(_))
    ));
}

/// Strides after a command step until |v − v_c| ≤ tol·(v_c or 1) holds for good.
fn settle(speeds: &[f64], target: f64, rel: f64, abs: f64) -> usize {
    let bad = |v: f64| (v - target).abs() > (rel * target).max(abs);
    speeds.iter().rposition(|&v| bad(v)).map_or(0, |i| i + 1)
}

/// Runs the command steps 5.55 → 4.5 → 6.5 → 5.55 m/s under the controller for `n` strides each;
/// returns per step (strides to 1 %, strides to 1e-4 m/s, overshoot) and, for the 4.5 m/s step,
/// the open-loop strides to 1e-4 m/s with δ fixed at the feed-forward value.
fn command_steps(eps: f64, n: usize) -> (Vec<(usize, usize, f64)>, usize) {
    let m = RunningParams {
        energy_regulation: eps,
        ..RunningParams::marathon()
    };
    let start = amplitude_for_speed(&m, 5.55).unwrap().cycle;
    let mut ctl = SpeedController::new(&m, 5.55).unwrap();
    let (mut v, mut h) = (start.fixed_point[1], start.apex_height);
    let mut out = Vec::new();
    let mut k_open = 0;
    for w in [5.55, 4.5, 6.5, 5.55].windows(2) {
        let (from, to) = (w[0], w[1]);
        let run = ctl
            .simulate(v, h, &vec![to; n], Tolerance::DEFAULT)
            .unwrap();
        let speeds: Vec<f64> = run.iter().map(|r| r.0).collect();
        let overshoot = speeds
            .iter()
            .map(|&s| {
                if to > from {
                    (s - to) / to
                } else {
                    (to - s) / to
                }
            })
            .fold(0.0, f64::max);
        out.push((
            settle(&speeds, to, 1e-2, 0.0),
            settle(&speeds, to, 0.0, 1e-4),
            overshoot,
        ));
        (v, h) = (run[n - 1].0, run[n - 1].1);
        if to == 4.5 {
            let g = amplitude_for_speed(&m, to).unwrap();
            let map = quartic_gait::analysis::ApexMap {
                params: g.params,
                tol: Tolerance::DEFAULT,
            };
            let (mut zv, mut zh) = (start.fixed_point[1], start.apex_height);
            let mut open = Vec::new();
            for _ in 0..600 {
                let (a, _) = map.stride(zv, zh).unwrap();
                (zv, zh) = (a.speed(), a.height());
                open.push(zv);
            }
            k_open = settle(&open, to, 0.0, 1e-4);
        }
    }
    eprintln!("ε = {eps}: (to 1 %, to 1e-4 m/s, overshoot) per step {out:?}; open loop {k_open}");
    (out, k_open)
}

#[test]
fn controller_meets_the_step_specification_at_strong_regulation() {
    // ε = 50 m⁻² on the marathon geometry: ≤ 6 strides to 1 %, ≤ 15 to 1e-4 m/s, ≤ 2 % overshoot.
    let (steps, k_open) = command_steps(50.0, 20);
    for (i, (k1, k4, over)) in steps.iter().enumerate() {
        assert!(
            *k1 <= 6 && *k4 <= 15 && *over <= 0.02,
            "step {i}: {k1}, {k4}, {over}"
        );
    }
    let worst = steps.iter().map(|s| s.1).max().unwrap();
    assert!(
        k_open > 3 * worst,
        "open loop {k_open} strides vs closed loop ≤ {worst}"
    );
}

#[test]
fn controller_at_the_marathon_regulation_is_bounded_by_physics() {
    // ε = 5 m⁻²: the quartic term can change the stride energy by only tens of joules, while
    // 5.55 → 6.5 m/s needs ½·m·Δ(v²) ≈ 315 J, so the spec above is out of reach; the controller
    // still converges without overshoot and much faster than the open loop.
    let (steps, k_open) = command_steps(5.0, 120);
    for (i, (_, k4, over)) in steps.iter().enumerate() {
        assert!(
            *k4 < 120 && *over <= 0.02,
            "step {i}: {k4} strides, overshoot {over}"
        );
    }
    let k4_down = steps[0].1;
    assert!(
        k_open > 2 * k4_down,
        "open loop {k_open} vs closed loop {k4_down} strides"
    );
}
