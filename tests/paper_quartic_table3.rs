//! Table III and Fig. 8 of the quartic paper: the marathon limit cycle at ε = 5 m⁻², δ = 0.1219 m.
//! Fixed point (1.396, 5.461, 0.0355, 0), T* = 346 ms, t_c, t_f, DF, f_max (leg-force
//! magnitude), touchdown angle, v_y and Δℓ, each within 0.5 % of the printed value.

mod common;
use common::assert_rel;
use quartic_gait::analysis::fixed_point;
use quartic_gait::model::running::RunningParams;

#[test]
fn marathon_limit_cycle_reproduces_table_iii() {
    let lc = fixed_point(RunningParams::marathon(), None).unwrap();
    let (x, m) = (lc.fixed_point, lc.metrics);
    let tol = 5e-3;
    assert_rel("x* [m]", x[0], 1.396, tol);
    assert_rel("ẋ* [m/s]", x[1], 5.461, tol);
    assert_rel("y* [m]", x[2], 0.0355, tol);
    assert_eq!(x[3], 0.0);
    assert_rel("T* [ms]", m.period * 1e3, 346.0, tol);
    assert_rel("t_c [ms]", m.contact_time * 1e3, 176.0, tol);
    assert_rel("t_f [ms]", m.flight_time * 1e3, 170.0, tol);
    assert_rel("DF", m.duty_factor, 0.254, tol);
    assert_rel("f_max [N]", m.peak_force, 1725.5, tol);
    assert_rel("α_o [deg]", m.touchdown_angle_deg, 62.24, tol);
    assert_rel("v_y [m/s]", m.touchdown_vy, -0.835, tol);
    assert_rel("Δℓ [cm]", m.max_compression * 100.0, 17.28, tol);
}

#[test]
fn speed_regulated_column_at_delta_0_1247() {
    // Table III, last column: δ = 0.1247 m gives v_x = 5.55 m/s.
    let p = RunningParams::marathon().with_amplitude(0.1247).unwrap();
    let lc = fixed_point(p, None).unwrap();
    let (x, m) = (lc.fixed_point, lc.metrics);
    let tol = 5e-3;
    assert_rel("v_x [m/s]", x[1], 5.55, tol);
    assert_rel("t_c [ms]", m.contact_time * 1e3, 175.0, tol);
    assert_rel("DF", m.duty_factor, 0.249, tol);
    assert_rel("f_max [N]", m.peak_force, 1768.5, tol);
    assert_rel("α_o [deg]", m.touchdown_angle_deg, 61.9, tol);
    assert_rel("v_y [m/s]", m.touchdown_vy, -0.868, tol);
    assert_rel("Δℓ [cm]", m.max_compression * 100.0, 17.68, tol);
}
