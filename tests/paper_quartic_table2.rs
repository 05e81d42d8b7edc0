//! Table II of the quartic paper: the marathon-pace parameterization of §V-A, eqs. (16)–(23).
//! Every derived quantity within 0.1 % of the printed value.

mod common;
use common::assert_rel;
use quartic_gait::model::parameterization::GaitSpec;

#[test]
fn marathon_design_reproduces_table_ii() {
    let spec = GaitSpec {
        speed: 5.55,
        mass: 55.17,
        leg_length: 1.0,
        contact_time: 0.170,
        duty_factor: 0.25,
        gravity: 9.81,
    };
    let d = spec.design().unwrap();
    let tol = 1e-3;
    assert_rel("f_max [N]", d.f_max, 1700.0, tol);
    assert_rel("α_o [deg]", d.touchdown_angle_deg, 61.9, tol);
    assert_rel("v_y(t_TD) [m/s]", d.touchdown_vy, -0.834, tol);
    assert_rel("μ", d.vbla_mu, 0.493, tol);
    assert_rel("Δℓ [m]", d.max_compression, 0.173, tol);
    assert_rel("k_p [N/m]", d.stiffness, 9824.0, tol);
    assert_rel("ω [rad/s]", d.omega, 13.34, tol);
    assert_rel("α [m]", d.alpha, 0.0551, tol);
    assert_rel("δ [m]", d.amplitude, 0.1219, tol);
    assert_rel("t_f [s]", d.flight_time, 0.170, 1e-9);
}

#[test]
fn design_rejects_a_gait_without_flight() {
    let spec = GaitSpec {
        speed: 5.55,
        mass: 55.17,
        leg_length: 1.0,
        contact_time: 0.170,
        duty_factor: 0.6,
        gravity: 9.81,
    };
    let e = spec.design().unwrap_err().to_string();
    assert!(e.contains("duty_factor"), "{e}");
}
