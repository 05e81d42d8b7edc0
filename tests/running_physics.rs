//! Physics of the running model: energy conservation at ε = 0, zero leg force at touchdown and
//! liftoff, time symmetry of the stance, and event times against a much tighter run.

mod common;
use quartic_gait::integrate::Tolerance;
use quartic_gait::model::running::RunningParams;
use quartic_gait::sim::{EventKind, RunningSim, StanceMonitors};

fn conservative() -> RunningParams {
    RunningParams {
        energy_regulation: 0.0,
        ..RunningParams::marathon()
    }
}

#[test]
fn energy_is_conserved_without_regulation_over_1000_strides() {
    // ε = 0: a conservative spring-mass model; relative drift ≤ 1e-9 over 1000 strides.
    let mut sim = RunningSim::at_apex(conservative(), 0.0, 5.4, 0.93, Tolerance::DEFAULT).unwrap();
    let e0 = sim.energy();
    let mut worst: f64 = 0.0;
    for _ in 0..1000 {
        sim.next_apex(&mut ()).unwrap();
        worst = worst.max((sim.energy() / e0 - 1.0).abs());
    }
    eprintln!("relative energy drift over 1000 strides: {worst:e}");
    assert!(worst <= 1e-9, "relative energy drift {worst:e}");
}

#[test]
fn leg_force_is_zero_at_touchdown_and_liftoff() {
    let mut sim = common::marathon_sim();
    let mut seen = 0;
    for _ in 0..200 {
        let Some(e) = sim.next_event(f64::INFINITY).unwrap() else {
            continue;
        };
        if matches!(e.kind, EventKind::Touchdown | EventKind::Liftoff) {
            // Evaluate the stance force at the event state with the stance's contact point.
            let f = quartic_gait::model::running::Stance::new(sim.params(), sim.stance().foot)
                .force(&e.x)
                .norm();
            assert!(f < 1e-6, "{:?}: |f| = {f} N", e.kind);
            seen += 1;
        }
    }
    assert!(seen > 50);
}

#[test]
fn stance_at_the_fixed_point_is_time_symmetric() {
    // Mid-stance (ṡ = 0) halves the contact, and liftoff mirrors touchdown (ẏ, angle) to within
    // what the energy regulation breaks: ε = 5 at the marathon gait.
    let lc = quartic_gait::analysis::fixed_point(RunningParams::marathon(), None).unwrap();
    let mut sim = RunningSim::at_apex(
        RunningParams::marathon(),
        0.0,
        lc.fixed_point[1],
        lc.apex_height,
        Tolerance::DEFAULT,
    )
    .unwrap();
    sim.next_apex(&mut ()).unwrap();
    let st = *sim.stance();
    let half = st.contact_time() / 2.0;
    let t_mid = st.t_max_compression - st.t_touchdown;
    // Measured: mid-stance 0.6 % early of the half contact time at ε = 5.
    assert!(
        (t_mid / half - 1.0).abs() < 1e-2,
        "mid-stance at {t_mid} s of {}",
        st.contact_time()
    );
    let (td, lo) = (st.touchdown_state, st.liftoff_state);
    assert!(
        (lo[1] / td[1] - 1.0).abs() < 1e-9,
        "ẋ at liftoff equals ẋ at touchdown on the cycle"
    );
    assert!(
        (lo[3] / -td[3] - 1.0).abs() < 2e-2,
        "ẏ: touchdown {} liftoff {}",
        td[3],
        lo[3]
    );
    // Mirror image about the vertical through the foot: x_lo − foot = foot − x_td.
    let mirror = (lo[0] - st.foot.x) - (st.foot.x - td[0]);
    assert!(mirror.abs() < 5e-3, "horizontal mirror error {mirror} m");

    // Without energy regulation the symmetry is exact up to the integration tolerance.
    let p = RunningParams {
        energy_regulation: 0.0,
        ..RunningParams::marathon()
    };
    let lc0 = quartic_gait::analysis::fixed_point(p, Some((lc.fixed_point[1], lc.apex_height)));
    if let Ok(lc0) = lc0 {
        let mut sim = RunningSim::at_apex(
            p,
            0.0,
            lc0.fixed_point[1],
            lc0.apex_height,
            Tolerance::DEFAULT,
        )
        .unwrap();
        sim.next_apex(&mut ()).unwrap();
        let st = *sim.stance();
        let t_mid = st.t_max_compression - st.t_touchdown;
        assert!((t_mid - st.contact_time() / 2.0).abs() < 1e-9);
        assert!((st.liftoff_state[3] + st.touchdown_state[3]).abs() < 1e-8);
    }
}

#[test]
fn events_agree_with_a_much_tighter_run() {
    let run = |tol: Tolerance| {
        let mut sim = RunningSim::at_apex(RunningParams::marathon(), 0.0, 5.2, 0.95, tol).unwrap();
        let mut events = Vec::new();
        for _ in 0..20 {
            sim.next_apex(&mut events).unwrap();
        }
        events
    };
    let loose = run(Tolerance::DEFAULT);
    let tight = run(Tolerance {
        rtol: 1e-14,
        atol: 1e-15,
    });
    assert_eq!(loose.len(), tight.len());
    let worst = loose
        .iter()
        .zip(&tight)
        .map(|(a, b)| {
            assert_eq!(a.kind, b.kind);
            (a.t - b.t).abs()
        })
        .fold(0.0, f64::max);
    eprintln!("worst event-time difference against rtol 1e-14: {worst:e} s");
    assert!(worst <= 1e-9, "worst event-time difference {worst:e} s");
}

#[test]
fn stance_monitors_change_what_is_reported_not_the_trajectory() {
    // StanceMonitors::None (the apex map's setting) gives the same apexes bit for bit, no
    // MaxCompression or PeakForce events, and NaN for the stance fields they would fill.
    let start = |m| {
        RunningSim::at_apex(
            RunningParams::marathon(),
            0.0,
            5.2,
            0.95,
            Tolerance::DEFAULT,
        )
        .unwrap()
        .with_monitors(m)
    };
    let (mut all, mut none) = (start(StanceMonitors::All), start(StanceMonitors::None));
    let (mut ev_all, mut ev_none) = (Vec::new(), Vec::new());
    for _ in 0..50 {
        let (a, b) = (
            all.next_apex(&mut ev_all).unwrap(),
            none.next_apex(&mut ev_none).unwrap(),
        );
        assert_eq!(a, b);
        assert!(all.stance().peak_force > 0.0 && all.stance().max_compression > 0.0);
        assert!(none.stance().peak_force.is_nan() && none.stance().max_compression.is_nan());
        assert_eq!(all.stance().t_liftoff, none.stance().t_liftoff);
    }
    let count = |ev: &[quartic_gait::sim::Event], k| ev.iter().filter(|e| e.kind == k).count();
    for k in [EventKind::MaxCompression, EventKind::PeakForce] {
        assert_eq!(count(&ev_all, k), 50, "{k:?}");
        assert_eq!(count(&ev_none, k), 0, "{k:?}");
    }
    for k in [EventKind::Touchdown, EventKind::Liftoff, EventKind::Apex] {
        assert_eq!(count(&ev_all, k), count(&ev_none, k), "{k:?}");
    }
}
