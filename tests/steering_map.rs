//! The steering map of the 3-D template: steady turning gaits, their heading change per stride
//! against the Floquet sensitivity ∂ψ'/∂φ, the mirror symmetry, the friction requirement of the
//! straight gait, and the limit of the stable turns.

use quartic_gait::analysis::SHOOTING_TOLERANCE;
use quartic_gait::analysis::spatial::{
    FRICTION_COEFFICIENT, LimitReason, spatial_apex_stability, steering_curve, turning_gait,
};
use quartic_gait::math::Vec3;
use quartic_gait::model::running::RunningParams;
use quartic_gait::model::running::spatial::LegPlacement;

#[test]
fn small_turns_follow_the_floquet_steering_sensitivity_and_mirror() {
    let m = RunningParams::marathon();
    let v = 5.0;
    let straight = turning_gait(&m, v, 0.0, None).unwrap();
    assert!(straight.heading_change.abs() < 1e-12);
    let p = m.with_amplitude(straight.amplitude).unwrap();
    let st = spatial_apex_stability(
        &p,
        &LegPlacement::VBLA,
        &Vec3::new(0.0, 0.0, straight.apex_height),
        &Vec3::new(v, 0.0, 0.0),
        SHOOTING_TOLERANCE,
    )
    .unwrap();
    // The sagittal multipliers of the straight 3-D gait are those of the Floquet analysis.
    assert!((straight.multipliers[0] - st.sagittal[0].re).abs() < 1e-6);
    let phi = 1e-3;
    let left = turning_gait(&m, v, phi, Some(&straight)).unwrap();
    let right = turning_gait(&m, v, -phi, Some(&straight)).unwrap();
    // Δψ(φ) = ∂ψ'/∂φ·φ + O(φ²)... and odd in φ, so + O(φ³).
    let slope = left.heading_change / phi;
    assert!(
        (slope - st.heading_steering_gain).abs() < 1e-5 * st.heading_steering_gain,
        "Δψ/φ = {slope}, ∂ψ'/∂φ = {}",
        st.heading_steering_gain
    );
    assert!((left.heading_change + right.heading_change).abs() < 1e-10);
    assert!((left.amplitude - right.amplitude).abs() < 1e-10);
    println!(
        "∂ψ'/∂φ at {v} m/s = {:.6} rad/rad ({:.6} rad/s per rad over T = {:.4} s)",
        st.heading_steering_gain,
        st.heading_steering_gain / straight.period,
        straight.period
    );
}

#[test]
fn the_largest_stable_turn_at_each_speed() {
    let m = RunningParams::marathon();
    for v in [4.5, 5.0, 5.46, 6.0] {
        let c = steering_curve(&m, v, 6, FRICTION_COEFFICIENT).unwrap();
        let l = c.limit;
        let g = l.gait;
        println!(
            "{v} m/s: φ_max {:.4} rad, ψ̇_max {:.4} rad/s (radius {:.2} m, Δψ {:.4} rad/stride), a_lat {:.3} m/s², peak force {:.1} N, friction {:.3}, δ {:.5} m, h {:.4} m, T {:.4} s, t_c {:.4} s, multipliers {:?}, {:?}",
            g.steering,
            g.yaw_rate,
            g.radius,
            g.heading_change,
            g.lateral_acceleration,
            g.peak_force,
            g.friction_required,
            g.amplitude,
            g.apex_height,
            g.period,
            g.contact_time,
            g.multipliers,
            l.reason
        );
        // The turns are limited by a period doubling of the sagittal map, well inside the
        // friction cone (the leg's inclination stays below atan 0.8).
        assert_eq!(l.reason, LimitReason::Unstable, "{v} m/s");
        assert!(
            (g.multiplier_modulus - 1.0).abs() < 1e-3,
            "{:?}",
            g.multipliers
        );
        assert!(g.multipliers[0] < -0.99, "{:?}", g.multipliers);
        assert!(g.friction_required < FRICTION_COEFFICIENT);
        // The map is monotone up to the limit.
        for w in c.gaits.windows(2) {
            assert!(w[1].heading_change > w[0].heading_change);
            assert!(w[1].yaw_rate > w[0].yaw_rate);
        }
        // Speed held by δ: every turning gait runs at v.
        assert!(c.gaits.iter().all(|g| g.speed == v && g.residual < 1e-9));
        println!(
            "  straight: sagittal multipliers {:?}",
            c.gaits[0].multipliers
        );
    }
    // Just beyond the limit the turning gait is unstable (or no longer exists).
    let c = steering_curve(&m, 5.0, 2, FRICTION_COEFFICIENT).unwrap();
    let phi = c.limit.gait.steering + 0.01;
    match turning_gait(&m, 5.0, phi, Some(&c.limit.gait)) {
        Ok(g) => {
            println!(
                "5 m/s, φ = {phi:.4}: ψ̇ = {:.4} rad/s, multipliers {:?}",
                g.yaw_rate, g.multipliers
            );
            assert!(!g.is_stable() && g.multipliers[0] < -1.0);
        }
        Err(e) => println!("5 m/s, φ = {phi:.4}: {e}"),
    }
}
