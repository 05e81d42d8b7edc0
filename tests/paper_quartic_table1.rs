//! Table I of the quartic paper: stability of the running model (m = 50 kg, ℓ0 = 1 m, μ = 0.5,
//! δ = 0.1 m, ω = 6π s⁻¹), iterated from the touchdown state X(0) = (0, 2.5, 0, −4.46) until
//! ‖X_k − X_{k−1}‖ < 1e-4. Tolerances: x*, ẋ*, y*, T* within 0.5 %; k within 25 % (the paper used
//! ode45 with a 1 ms step cap).

mod common;
use common::{assert_rel, table1};
use quartic_gait::analysis::{fixed_point, iterate_from_touchdown};
use quartic_gait::integrate::Tolerance;
use quartic_gait::math::Vec2;

/// ε, x*, ẋ*, y*, T* [ms], k — copied from Table I.
const TABLE_I: [(f64, f64, f64, f64, f64, usize); 6] = [
    (1.0, 0.960, 2.662, 0.185, 563.0, 403),
    (5.0, 0.956, 2.657, 0.184, 561.0, 114),
    (10.0, 0.955, 2.655, 0.183, 561.0, 54),
    (15.0, 0.956, 2.657, 0.183, 561.0, 68),
    (20.0, 0.957, 2.660, 0.183, 561.0, 67),
    (25.0, 0.958, 2.663, 0.183, 561.0, 66),
];

#[test]
fn every_row_at_the_stopping_stride() {
    for (eps, x, xd, y, t_ms, k) in TABLE_I {
        let p = table1(eps);
        let c = iterate_from_touchdown(p, Vec2::new(2.5, -4.46), 1e-4, 2000, Tolerance::DEFAULT)
            .unwrap();
        let row = format!("ε = {eps}");
        assert_rel(&format!("{row} x*"), c.state[0], x, 5e-3);
        assert_rel(&format!("{row} ẋ*"), c.state[1], xd, 5e-3);
        assert_rel(&format!("{row} y*"), c.state[2], y, 5e-3);
        assert_eq!(c.state[3], 0.0, "{row}: the apex has ẏ = 0 exactly");
        assert_rel(&format!("{row} T*"), c.period * 1e3, t_ms, 5e-3);
        assert_rel(&format!("{row} k"), c.strides as f64, k as f64, 0.25);
    }
}

#[test]
fn newton_fixed_point_is_the_limit_of_the_iteration() {
    for (eps, ..) in TABLE_I {
        let p = table1(eps);
        let lc = fixed_point(p, None).unwrap();
        assert!(lc.residual < 1e-10, "ε = {eps}: ‖F‖ = {:e}", lc.residual);
        // At the paper's stopping stride the iterate is within 1 % of the fixed point …
        let c = iterate_from_touchdown(p, Vec2::new(2.5, -4.46), 1e-4, 2000, Tolerance::DEFAULT)
            .unwrap();
        for i in 0..3 {
            assert_rel(
                &format!("ε = {eps} X[{i}]"),
                c.state[i],
                lc.fixed_point[i],
                1e-2,
            );
        }
        // … and iterating on converges to it.
        let c = iterate_from_touchdown(p, Vec2::new(2.5, -4.46), 1e-11, 20_000, Tolerance::DEFAULT)
            .unwrap();
        for i in 0..3 {
            let d = (c.state[i] - lc.fixed_point[i]).abs();
            assert!(
                d < 1e-7,
                "ε = {eps}: X[{i}] iterated {} vs Newton {} ({d:e})",
                c.state[i],
                lc.fixed_point[i]
            );
        }
    }
}
