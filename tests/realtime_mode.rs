//! Real-time mode: advancing by exactly dt (1 ms, 0.2 ms) gives the same trajectory as the
//! adaptive mode (≤ 1e-8 m after 100 strides) and the same event times (≤ 1e-9 s).

use quartic_gait::integrate::Tolerance;
use quartic_gait::model::running::RunningParams;
use quartic_gait::sim::{Event, EventBuffer, EventKind, RunningSim};

fn adaptive(strides: usize) -> (Vec<Event>, RunningSim) {
    let mut sim = RunningSim::at_apex(
        RunningParams::marathon(),
        0.0,
        5.2,
        0.95,
        Tolerance::DEFAULT,
    )
    .unwrap();
    let mut events = Vec::new();
    for _ in 0..strides {
        sim.next_apex(&mut events).unwrap();
    }
    (events, sim)
}

fn realtime(dt: f64, t_end: f64) -> (Vec<Event>, RunningSim) {
    let mut sim = RunningSim::at_apex(
        RunningParams::marathon(),
        0.0,
        5.2,
        0.95,
        Tolerance::DEFAULT,
    )
    .unwrap();
    let mut events = Vec::new();
    let mut buf = EventBuffer::<8>::default();
    let mut k: u64 = 0;
    loop {
        k += 1;
        let t = (k as f64 * dt).min(t_end);
        buf.clear();
        sim.advance_to(t, &mut buf).unwrap();
        assert_eq!(sim.t(), t, "lands exactly on the tick");
        events.extend(buf.iter().copied());
        if t >= t_end {
            break;
        }
    }
    assert_eq!(buf.dropped(), 0);
    (events, sim)
}

#[test]
fn realtime_matches_adaptive_at_1ms_and_0_2ms() {
    let (ev_a, mut sim_a) = adaptive(100);
    // Compare 5 ms after the 100th apex (still in flight, which is closed form in both).
    let t_end = sim_a.t() + 5e-3;
    sim_a.advance_to(t_end, &mut ()).unwrap();
    for dt in [1e-3, 2e-4] {
        let (ev_r, sim_r) = realtime(dt, t_end);
        assert_eq!(ev_a.len(), ev_r.len(), "dt = {dt}: same events");
        let mut worst_t: f64 = 0.0;
        for (a, r) in ev_a.iter().zip(&ev_r) {
            assert_eq!(a.kind, r.kind);
            assert_eq!(a.stride, r.stride);
            worst_t = worst_t.max((a.t - r.t).abs());
        }
        eprintln!("dt = {dt}: worst event dt {worst_t:e}");
        assert!(
            worst_t <= 1e-9,
            "dt = {dt}: event times differ by {worst_t:e} s"
        );
        let (xa, xr) = (sim_a.state(), sim_r.state());
        let dpos = ((xa[0] - xr[0]).powi(2) + (xa[2] - xr[2]).powi(2)).sqrt();
        eprintln!("dt = {dt}: position difference after 100 strides {dpos:e} m");
        assert!(
            dpos <= 1e-8,
            "dt = {dt}: position differs by {dpos:e} m after 100 strides"
        );
        assert_eq!(
            ev_r.iter().filter(|e| e.kind == EventKind::Apex).count(),
            100
        );
    }
}
