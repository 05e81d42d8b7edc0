//! The quartic running model in three dimensions (`model::running::spatial`, `sim::SpatialSim`):
//! the planar model is its exact special case at any heading, energy and the angular momentum
//! about the foot's vertical are conserved where the physics says so, the events are where their
//! guards put them, the steering offset turns the heading the way it says, and the real-time mode
//! is the offline mode sampled.

use quartic_gait::integrate::Tolerance;
use quartic_gait::math::{Vec2, Vec3};
use quartic_gait::model::running::spatial::{LegPlacement, SpatialStance, position, velocity};
use quartic_gait::model::running::{RunningParams, Stance};
use quartic_gait::model::{Linearization, VectorField};
use quartic_gait::sim::{
    Event, EventKind, RunningSim, SpatialEvent, SpatialSim, StanceMonitors, wrap_angle,
};

fn marathon_apex() -> (f64, f64) {
    let lc = quartic_gait::analysis::fixed_point(RunningParams::marathon(), None).unwrap();
    (lc.fixed_point[1], lc.apex_height)
}

fn spatial_at(params: RunningParams, placement: LegPlacement, heading: f64) -> SpatialSim {
    let (v, h) = marathon_apex();
    let (s, c) = heading.sin_cos();
    SpatialSim::at_apex(
        params,
        placement,
        0.0,
        Vec3::new(1.5, -2.0, h),
        Vec3::new(v * c, v * s, 0.0),
        Tolerance::DEFAULT,
    )
    .unwrap()
}

/// A planar event mapped into the vertical plane at `heading` through (1.5, −2).
fn rotate(e: &Event, heading: f64) -> ([f64; 6], Vec3) {
    let (s, c) = heading.sin_cos();
    let x = e.x;
    (
        [
            1.5 + c * x[0],
            -2.0 + s * x[0],
            x[2],
            c * x[1],
            s * x[1],
            x[3],
        ],
        Vec3::new(1.5 + c * e.foot.x, -2.0 + s * e.foot.x, e.foot.y),
    )
}

#[test]
fn a_run_in_a_vertical_plane_is_the_planar_model_at_any_heading() {
    // 20 strides of the marathon gait with pure VBLA: every event (kind, time, state, foot) of
    // the spatial run equals the planar one rotated into its plane, to 1e-9 (absolute, SI).
    let (v, h) = marathon_apex();
    let p = RunningParams::marathon();
    let mut planar = Vec::new();
    let mut sim = RunningSim::at_apex(p, 0.0, v, h, Tolerance::DEFAULT).unwrap();
    for _ in 0..20 {
        sim.next_apex(&mut planar).unwrap();
    }
    for heading in [0.0, 0.7, 2.5, -1.9, std::f64::consts::PI] {
        let mut spatial: Vec<SpatialEvent> = Vec::new();
        let mut s3 = spatial_at(p, LegPlacement::VBLA, heading);
        for _ in 0..20 {
            s3.next_apex(&mut spatial).unwrap();
        }
        assert_eq!(spatial.len(), planar.len(), "heading {heading}");
        let mut worst: f64 = 0.0;
        for (a, b) in spatial.iter().zip(&planar) {
            assert_eq!(a.kind, b.kind);
            assert_eq!(a.stride, b.stride);
            let (x, foot) = rotate(b, heading);
            worst = worst.max((a.t - b.t).abs());
            for (i, xi) in x.iter().enumerate() {
                worst = worst.max((a.x[i] - xi).abs());
            }
            worst = worst.max((a.foot - foot).norm());
        }
        eprintln!("heading {heading}: largest difference {worst:e}");
        assert!(worst < 1e-9, "heading {heading}: {worst:e}");
        // The heading never moved.
        assert!(wrap_angle(s3.heading() - heading).abs() < 1e-12);
    }
}

#[test]
fn the_stance_field_and_its_force_equal_the_planar_ones_in_the_plane() {
    // At a stance state in the x–z plane the 6-D field is the 4-D field (rounding only).
    let p = RunningParams::marathon();
    let foot2 = Vec2::new(0.35, 0.0);
    let x4 = quartic_gait::math::Vector::<4>::new(0.02, 5.1, 0.91, -0.7);
    let x6 = quartic_gait::math::Vector::<6>::new(0.02, 0.0, 0.91, 5.1, 0.0, -0.7);
    let planar = Stance::new(&p, foot2);
    let spatial = SpatialStance::new(&p, Vec3::new(0.35, 0.0, 0.0));
    let (f4, f6) = (planar.rhs(0.0, &x4), spatial.rhs(0.0, &x6));
    for (a, b) in [(1, 3), (3, 5), (0, 0), (2, 2)] {
        assert!((f4[a] - f6[b]).abs() < 1e-12 * f4[a].abs().max(1.0));
    }
    assert_eq!(f6[4], 0.0);
    assert!((planar.force(&x4).x - spatial.force(&x6).x).abs() < 1e-9);
}

#[test]
fn the_stance_jacobian_matches_finite_differences() {
    // ∂f/∂x of the spatial stance off the plane (a foot beside the path), against central
    // differences with h = 1e-6: agreement to 1e-6 relative to the largest entry.
    let p = RunningParams::marathon();
    let stance = SpatialStance::new(&p, Vec3::new(0.3, 0.12, 0.0));
    let x = quartic_gait::math::Vector::<6>::new(0.0, 0.01, 0.93, 5.2, 0.3, -0.8);
    let j = stance.dfdx(0.0, &x);
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    for c in 0..6 {
        let mut xp = x;
        let mut xm = x;
        xp[c] += h;
        xm[c] -= h;
        let d = (stance.rhs(0.0, &xp) - stance.rhs(0.0, &xm)) / (2.0 * h);
        for r in 0..6 {
            worst = worst.max((d[r] - j[(r, c)]).abs());
        }
    }
    let scale = j.amax();
    eprintln!("largest |J − J_fd| {worst:e} of max |J| {scale:e}");
    assert!(worst <= 1e-6 * scale);
}

#[test]
fn energy_is_conserved_without_regulation_while_turning() {
    // ε = 0 and a steering offset of 0.1 rad: every stance is out of its velocity's plane, and
    // the mechanical energy stays put to 3e-9 relative over 300 strides (DOP853 at the default
    // tolerance loses about 3e-12 of it per stride).
    let p = RunningParams {
        energy_regulation: 0.0,
        ..RunningParams::marathon()
    };
    let mut sim = spatial_at(p, LegPlacement::Vbla { steering: 0.1 }, 0.3);
    let e0 = sim.energy();
    let mut worst: f64 = 0.0;
    for _ in 0..300 {
        sim.next_apex(&mut ()).unwrap();
        worst = worst.max((sim.energy() / e0 - 1.0).abs());
    }
    eprintln!("relative energy drift over 300 turning strides: {worst:e}");
    assert!(worst <= 1e-9, "{worst:e}");
    assert!(
        sim.heading() > 0.3 + 1.0,
        "it turned left: {}",
        sim.heading()
    );
}

#[test]
fn angular_momentum_about_the_foot_vertical_is_conserved_in_stance() {
    // The leg force passes through the foot and gravity is vertical, so L_z about the foot is
    // constant over the stance: to 1e-9 relative between touchdown and liftoff.
    let mut sim = spatial_at(
        RunningParams::marathon(),
        LegPlacement::Vbla { steering: 0.08 },
        -0.4,
    );
    for _ in 0..10 {
        sim.next_apex(&mut ()).unwrap();
        let st = sim.stance();
        let lz = |x: &quartic_gait::math::Vector<6>| {
            let r = position(x) - st.foot;
            r.cross(&velocity(x)).z
        };
        let (a, b) = (lz(&st.touchdown_state), lz(&st.liftoff_state));
        assert!(a.abs() > 1e-3, "the stance is off its plane: L_z = {a}");
        assert!((a - b).abs() <= 1e-9 * a.abs(), "L_z {a} → {b}");
    }
}

#[test]
fn events_are_where_their_guards_put_them() {
    let p = RunningParams::marathon();
    let mut sim = spatial_at(p, LegPlacement::Vbla { steering: -0.05 }, 1.0);
    let mut events: Vec<SpatialEvent> = Vec::new();
    for _ in 0..20 {
        sim.next_apex(&mut events).unwrap();
    }
    for e in &events {
        let leg = (position(&e.x) - e.foot).norm();
        match e.kind {
            EventKind::Touchdown => {
                assert!(e.foot.z.abs() < 1e-12);
                assert!((leg - p.leg_length).abs() < 1e-9, "touchdown leg {leg}");
                assert!(e.x[5] < 0.0);
            }
            EventKind::Liftoff => assert!((leg - p.leg_length).abs() < 1e-9, "liftoff {leg}"),
            EventKind::Apex => assert_eq!(e.x[5], 0.0),
            EventKind::MaxCompression => {
                let ld = (position(&e.x) - e.foot).dot(&velocity(&e.x));
                assert!(ld.abs() < 1e-8, "ṡ·ℓ at mid-stance {ld}");
            }
            EventKind::PeakForce => {
                let st = SpatialStance::new(&p, e.foot);
                assert!(st.force_rate(&e.x).abs() < 1e-3 * st.force(&e.x).norm());
            }
            EventKind::Fall => panic!("fell"),
        }
    }
    assert_eq!(events.len(), 100);
}

#[test]
fn a_left_steering_offset_turns_left_and_a_right_one_right() {
    for (phi, sign) in [(0.05, 1.0), (-0.05, -1.0)] {
        let mut sim = spatial_at(
            RunningParams::marathon(),
            LegPlacement::Vbla { steering: phi },
            0.0,
        );
        let a = sim.next_apex(&mut ()).unwrap();
        assert!(sign * a.heading() > 1e-3, "φ = {phi}: Δψ = {}", a.heading());
        assert!(
            (sim.stance().heading_change() - a.heading()).abs() < 1e-12,
            "the heading changes in stance only"
        );
    }
}

#[test]
fn real_time_mode_is_the_offline_mode_sampled() {
    // Ticks of 1 ms over 3 s while turning: the same events at the same times (to 1e-9 s) as
    // event-to-event, and the clock lands exactly on each tick.
    let placement = LegPlacement::Vbla { steering: 0.07 };
    let mut off = spatial_at(RunningParams::marathon(), placement, 0.2);
    let mut rt = off.clone();
    let mut offline: Vec<SpatialEvent> = Vec::new();
    while off.t() < 3.0 {
        off.next_apex(&mut offline).unwrap();
    }
    let mut online: Vec<SpatialEvent> = Vec::new();
    for k in 1..=3000 {
        let t = f64::from(k) * 1e-3;
        rt.advance_to(t, &mut online).unwrap();
        assert_eq!(rt.t(), t);
    }
    let n = online.len();
    assert!(n > 40);
    for (a, b) in online.iter().zip(&offline[..n]) {
        assert_eq!(a.kind, b.kind);
        assert!((a.t - b.t).abs() < 1e-9, "{:?} {} vs {}", a.kind, a.t, b.t);
    }
}

#[test]
fn fixed_attack_places_the_leg_at_its_world_angle() {
    let p = RunningParams::marathon();
    let placement = LegPlacement::FixedAttack {
        azimuth: 0.3,
        angle: 1.1,
    };
    let mut sim = spatial_at(p, placement, 0.3).with_monitors(StanceMonitors::None);
    sim.next_apex(&mut ()).unwrap();
    let st = sim.stance();
    let d = (st.foot - position(&st.touchdown_state)) / p.leg_length;
    assert!((d.z + 1.1f64.sin()).abs() < 1e-12);
    assert!((d.y.atan2(d.x) - 0.3).abs() < 1e-12);
    assert!((st.touchdown_angle - 1.1).abs() < 1e-12);
    assert!(st.peak_force.is_nan());
}

#[test]
fn bad_input_is_refused_with_a_reason() {
    let p = RunningParams::marathon();
    let t = Tolerance::DEFAULT;
    let bad = |r: Result<SpatialSim, quartic_gait::sim::SimError>| r.unwrap_err().to_string();
    let e = bad(SpatialSim::at_apex(
        p,
        LegPlacement::Vbla { steering: f64::NAN },
        0.0,
        Vec3::new(0.0, 0.0, 0.9),
        Vec3::new(5.0, 0.0, 0.0),
        t,
    ));
    assert!(e.contains("placement"), "{e}");
    let e = bad(SpatialSim::at_apex(
        p,
        LegPlacement::VBLA,
        0.0,
        Vec3::new(0.0, f64::INFINITY, 0.9),
        Vec3::new(5.0, 0.0, 0.0),
        t,
    ));
    assert!(e.contains("finite"), "{e}");
    let e = bad(SpatialSim::at_apex(
        p,
        LegPlacement::VBLA,
        0.0,
        Vec3::new(0.0, 0.0, 0.9),
        Vec3::new(5.0, 0.0, -1.0),
        t,
    ));
    assert!(e.contains("ż = 0"), "{e}");
    let mut sim = spatial_at(p, LegPlacement::VBLA, 0.0);
    assert!(
        sim.set_placement(LegPlacement::Vbla {
            steering: f64::INFINITY
        })
        .is_err()
    );
    assert!(sim.push(Vec3::new(f64::NAN, 0.0, 0.0)).is_err());
    // Still runs as before.
    sim.next_apex(&mut ()).unwrap();
}

#[test]
fn a_placement_whose_foot_is_already_down_is_refused_and_the_old_one_kept() {
    // Late in the descent a placement that reaches further down would put the foot under the
    // floor before now: refused, the coming touchdown unchanged.
    let p = RunningParams::marathon();
    let mut sim = spatial_at(p, LegPlacement::VBLA, 0.0);
    let mut reference = sim.clone();
    let apex = sim.next_apex(&mut ()).unwrap();
    reference.next_apex(&mut ()).unwrap();
    let mut events: Vec<SpatialEvent> = Vec::new();
    events.extend(reference.next_event(f64::INFINITY).unwrap());
    let t_td = events[0].t;
    sim.advance_to(t_td - 1e-3, &mut ()).unwrap();
    let steep = LegPlacement::FixedAttack {
        azimuth: 0.0,
        angle: 1.5,
    };
    let err = sim.set_placement(steep).unwrap_err().to_string();
    assert!(err.contains("already"), "{err}");
    let e = sim.next_event(f64::INFINITY).unwrap().unwrap();
    assert_eq!(e.kind, EventKind::Touchdown);
    assert!((e.t - t_td).abs() < 1e-12);
    assert!(apex.t < t_td);
}
