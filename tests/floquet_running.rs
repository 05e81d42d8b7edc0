//! Floquet multipliers of the running model's apex map from the variational equations and
//! saltation matrices, checked against central finite differences of the return map itself.

mod common;
use quartic_gait::analysis::floquet::apex_stability;
use quartic_gait::analysis::{ApexMap, fixed_point};
use quartic_gait::integrate::Tolerance;
use quartic_gait::math::Vector;
use quartic_gait::model::running::RunningParams;

const TIGHT: Tolerance = Tolerance {
    rtol: 1e-13,
    atol: 1e-14,
};

fn check(p: RunningParams, speed: f64, height: f64, tol: f64) {
    let st = apex_stability(&p, speed, height, TIGHT).unwrap();
    let map = ApexMap {
        params: p,
        tol: TIGHT,
    };
    let fd = map
        .jacobian_fd(&Vector::<2>::new(speed, height), 1e-5)
        .unwrap();
    let err = (st.jacobian - fd).abs().max();
    assert!(
        err < tol,
        "variational {} vs fd {} (max error {err:e})",
        st.jacobian,
        fd
    );
}

#[test]
fn variational_jacobian_matches_finite_differences_at_and_off_the_fixed_point() {
    let m = RunningParams::marathon();
    let lc = fixed_point(m, None).unwrap();
    check(m, lc.fixed_point[1], lc.apex_height, 1e-6);
    check(m, lc.fixed_point[1] * 0.97, lc.apex_height + 0.01, 1e-6);
    for eps in [1.0, 5.0, 10.0, 15.0, 20.0, 25.0] {
        let p = common::table1(eps);
        let lc = fixed_point(p, None).unwrap();
        check(p, lc.fixed_point[1], lc.apex_height, 1e-6);
    }
}
