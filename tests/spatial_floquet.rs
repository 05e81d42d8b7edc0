//! Floquet multipliers of the 3-D template's apex map (variational equations and saltation
//! matrices) against the planar multipliers and against central finite differences of the 3-D
//! simulator, apex to apex; and the lateral multipliers of VBLA and of a fixed leg placement.

use quartic_gait::analysis::fixed_point;
use quartic_gait::analysis::floquet::apex_stability;
use quartic_gait::analysis::saltation::jacobian_fd;
use quartic_gait::analysis::spatial::{placement_jacobian, spatial_apex_stability};
use quartic_gait::integrate::Tolerance;
use quartic_gait::math::{Vec3, Vector};
use quartic_gait::model::running::RunningParams;
use quartic_gait::model::running::spatial::LegPlacement;
use quartic_gait::sim::{SimError, SpatialSim};

const TIGHT: Tolerance = Tolerance {
    rtol: 1e-13,
    atol: 1e-14,
};

/// One stride of the 3-D simulator from the apex (x, y, z, ẋ, ẏ) with amplitude δ and the leg
/// azimuth turned by φ: the next apex (x, y, z, ẋ, ẏ).
fn stride(
    p: &RunningParams,
    placement: &LegPlacement,
    a: &Vector<7>,
) -> Result<Vector<5>, SimError> {
    let params = p.with_amplitude(a[5])?;
    let placement = match *placement {
        LegPlacement::Vbla { .. } => LegPlacement::Vbla { steering: a[6] },
        LegPlacement::FixedAttack { angle, .. } => LegPlacement::FixedAttack {
            azimuth: a[6],
            angle,
        },
    };
    let mut sim = SpatialSim::at_apex(
        params,
        placement,
        0.0,
        Vec3::new(a[0], a[1], a[2]),
        Vec3::new(a[3], a[4], 0.0),
        TIGHT,
    )?;
    let apex = sim.next_apex(&mut ())?;
    Ok(Vector::<5>::from_fn(|i, _| apex.x[i]))
}

/// The variational Jacobian against central differences of the simulator (steps 1e-5·max(|x|, 1)).
fn check_against_fd(p: &RunningParams, placement: LegPlacement, pos: Vec3, vel: Vec3) -> f64 {
    let st = spatial_apex_stability(p, &placement, &pos, &vel, TIGHT).unwrap();
    let phi0 = match placement {
        LegPlacement::Vbla { steering } => steering,
        LegPlacement::FixedAttack { azimuth, .. } => azimuth,
    };
    let a0 =
        Vector::<7>::from_column_slice(&[pos.x, pos.y, pos.z, vel.x, vel.y, p.amplitude, phi0]);
    let fd = jacobian_fd(|a| stride(p, &placement, a), &a0, 1e-5).unwrap();
    let err = (st.full - fd).abs().max();
    assert!(
        err < 1e-6,
        "{placement:?}: variational {} vs fd {} (max error {err:e})",
        st.full,
        fd
    );
    err
}

#[test]
fn placement_jacobian_matches_finite_differences_of_the_placement_law() {
    let m = RunningParams::marathon();
    let v = Vec3::new(5.1, 0.4, -1.3);
    for placement in [
        LegPlacement::VBLA,
        LegPlacement::Vbla { steering: 0.3 },
        LegPlacement::Vbla { steering: -0.1 },
        LegPlacement::FixedAttack {
            azimuth: 0.2,
            angle: 1.1,
        },
    ] {
        let (d, dd_dv, dd_dphi) = placement_jacobian(&m, &placement, &v);
        assert!((d.norm() - 1.0).abs() < 1e-15);
        let h = 1e-6;
        for k in 0..3 {
            let (mut vp, mut vm) = (v, v);
            vp[k] += h;
            vm[k] -= h;
            let col = (placement.direction(&m, &vp) - placement.direction(&m, &vm)) / (2.0 * h);
            assert!(
                (col - dd_dv.column(k)).norm() < 1e-8,
                "{placement:?} ∂d/∂v_{k}"
            );
        }
        let turned = |dphi: f64| match placement {
            LegPlacement::Vbla { steering } => LegPlacement::Vbla {
                steering: steering + dphi,
            },
            LegPlacement::FixedAttack { azimuth, angle } => LegPlacement::FixedAttack {
                azimuth: azimuth + dphi,
                angle,
            },
        };
        let col = (turned(h).direction(&m, &v) - turned(-h).direction(&m, &v)) / (2.0 * h);
        assert!((col - dd_dphi).norm() < 1e-8, "{placement:?} ∂d/∂φ");
    }
}

#[test]
fn variational_jacobian_matches_finite_differences_of_the_simulator() {
    let m = RunningParams::marathon();
    let lc = fixed_point(m, None).unwrap();
    let (v, h) = (lc.fixed_point[1], lc.apex_height);
    // At the limit cycle along x, off it at a heading of 0.3 rad with steering, and turning hard.
    let cases = [
        (
            LegPlacement::VBLA,
            Vec3::new(0.0, 0.0, h),
            Vec3::new(v, 0.0, 0.0),
        ),
        (
            LegPlacement::Vbla { steering: 0.05 },
            Vec3::new(1.0, -2.0, h + 0.01),
            Vec3::new(0.97 * v * 0.3f64.cos(), 0.97 * v * 0.3f64.sin(), 0.0),
        ),
        (
            LegPlacement::Vbla { steering: -0.2 },
            Vec3::new(0.0, 0.5, h),
            Vec3::new(v * 1.02, 0.1, 0.0),
        ),
    ];
    for (placement, pos, vel) in cases {
        let err = check_against_fd(&m, placement, pos, vel);
        println!("{placement:?}: max |variational − fd| = {err:.2e}");
    }
}

#[test]
fn vbla_multipliers_are_the_planar_pair_and_a_neutral_heading() {
    let m = RunningParams::marathon();
    let lc = fixed_point(m, None).unwrap();
    let (v, h) = (lc.fixed_point[1], lc.apex_height);
    let planar = apex_stability(&m, v, h, TIGHT).unwrap();
    for psi in [0.0, 0.7] {
        let st = spatial_apex_stability(
            &m,
            &LegPlacement::VBLA,
            &Vec3::new(0.0, 0.0, h),
            &Vec3::new(v * f64::cos(psi), v * f64::sin(psi), 0.0),
            TIGHT,
        )
        .unwrap();
        if psi != 0.0 {
            // Off heading 0 the (ẋ, ẏ) coordinates mix; the full map is checked above.
            continue;
        }
        let sag = st.jacobian.fixed_view::<2, 2>(0, 0).into_owned();
        let err = (sag - planar.jacobian).abs().max();
        assert!(err < 1e-9, "sagittal {sag} vs planar {}", planar.jacobian);
        for k in 0..2 {
            assert!((st.sagittal[k].re - planar.multipliers[k].re).abs() < 1e-9);
            assert!((st.sagittal[k].im - planar.multipliers[k].im).abs() < 1e-9);
        }
        assert!(
            st.coupling < 1e-12,
            "mirror symmetry: coupling {}",
            st.coupling
        );
        for l in st.lateral {
            assert!((l - 1.0).abs() < 1e-9, "lateral {l}");
        }
        // The lateral block is [[1, 0], [L/v, 1]] (L the stride length): neutral heading, and a
        // heading error carried over the stride as a lateral offset.
        let lat = st.jacobian.fixed_view::<2, 2>(2, 2).into_owned();
        assert!((lat[(0, 0)] - 1.0).abs() < 1e-9 && lat[(0, 1)].abs() < 1e-9);
        let carried = st.stride_length / v;
        assert!((lat[(1, 0)] - carried).abs() < 1e-9 && (lat[(1, 1)] - 1.0).abs() < 1e-9);
        println!(
            "VBLA at {v:.4} m/s: sagittal {:?}, lateral {:?}, ∂ψ'/∂φ = {:.5}, ∂P/∂φ = {}, ∂P/∂δ = {}",
            st.sagittal,
            st.lateral,
            st.heading_steering_gain,
            st.steering_sensitivity,
            st.amplitude_sensitivity
        );
    }
}

#[test]
fn fixed_leg_placement_lateral_multipliers() {
    let m = RunningParams::marathon();
    let lc = fixed_point(m, None).unwrap();
    let (v, h) = (lc.fixed_point[1], lc.apex_height);
    let angle = lc.metrics.touchdown_angle_deg.to_radians();
    let fixed = LegPlacement::FixedAttack {
        azimuth: 0.0,
        angle,
    };
    let pos = Vec3::new(0.0, 0.0, h);
    let vel = Vec3::new(v, 0.0, 0.0);
    check_against_fd(&m, fixed, pos, vel);
    let st = spatial_apex_stability(&m, &fixed, &pos, &vel, TIGHT).unwrap();
    // Seipel & Holmes (2005): fixed leg placement is laterally unstable. The lateral-position
    // multiplier stays 1 (translation invariance), the heading one does not.
    assert!(st.coupling < 1e-12);
    assert!(st.lateral[0] > 1.3, "heading multiplier {}", st.lateral[0]);
    assert!((st.lateral[1] - 1.0).abs() < 1e-9);
    println!(
        "fixed attack {:.3}°: sagittal {:?}, lateral {:?}, jacobian {}",
        angle.to_degrees(),
        st.sagittal,
        st.lateral,
        st.jacobian
    );
}
