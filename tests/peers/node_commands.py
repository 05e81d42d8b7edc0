"""The peer commands the node and sees the gait follow; bad commands never reach the model.

- cmd_amplitude sets δ, effective from the next apex (the leg force stays continuous);
- cmd_vel turns speed regulation on: δ is set at every apex by the speed controller and
  last_apex_speed converges to the target (ε = 5, the default, and ε = 50); cmd_amplitude turns
  it off again;
- NaN, inf, negative, out-of-range speeds, speeds the amplitude cannot reach and δ ≤ α are
  rejected, counted in /diagnostics and warned about on /rosout;
- a 10 kHz command flood for 10 s loses no tick (its timing: benches/node_timing.sh).
"""

import math
import time

import qg_peer as q


def _latest_diag(reader, into: list):
    into.extend(q.take_all(reader))
    return q.diag_values(into[-1]) if into else {}


def test_commands_followed_and_bad_ones_rejected():
    peer = q.Peer()
    states_r = peer.reader("gait_state", q.GaitState, q.qos_reliable(5000))
    events_r = peer.reader("gait_events", q.GaitEvent, q.qos_reliable(1000, transient_local=True))
    diag_r = peer.reader("diagnostics", q.DiagnosticArray)
    rosout_r = peer.reader("rosout", q.Log, q.qos_rosout())
    vel_w = peer.writer("cmd_vel", q.Twist)
    amp_w = peer.writer("cmd_amplitude", q.Float64)
    with q.NodeProcess() as node:
        q.wait_until(lambda: states_r.take(N=1), 20, what="first gait_state")
        # Wait until the node's command readers match our writers, and our /rosout reader its
        # writer (the warnings below are looked for there).
        q.wait_until(lambda: vel_w.get_matched_subscriptions() and amp_w.get_matched_subscriptions()
                     and rosout_r.get_matched_publications(), 20, what="command readers and /rosout")
        q.take_all(states_r)
        q.take_all(events_r)

        amp_w.write(q.Float64(0.13))
        # Until δ = 0.13 is in force with its limit cycle's speed commanded (the worker's, a few
        # ticks to a stride after the switch) and the events up to the switch are here.
        states: list = []
        events: list = []

        def switched():
            states.extend(q.take_all(states_r))
            events.extend(q.take_all(events_r))
            return (states and states[-1].amplitude == 0.13 and 5.5 < states[-1].commanded_speed < 6.5
                    and events and q.stamp_ns(events[-1].header) >= q.stamp_ns(
                        next(s for s in states if s.amplitude == 0.13).header))

        q.wait_until(switched, what="δ = 0.13, its limit cycle's speed and the apex of the switch")
        # Bad commands; 2.0 m/s is inside [min_speed, max_speed] but out of the amplitude's reach
        # (the worker finds no limit cycle that slow), so it is rejected after the analysis.
        for v in (math.nan, math.inf, -1.0, 100.0, 2.0):
            vel_w.write(q.Twist(q.Vector3(v, 0, 0), q.Vector3(0, 0, 0)))
        for d in (0.01, math.nan, -0.2, q.ALPHA):
            amp_w.write(q.Float64(d))
        diags: list = []
        try:
            d = q.wait_until(lambda: (lambda v: v if v.get("rejected_commands") == "9" else None)(
                _latest_diag(diag_r, diags)), what="rejected_commands = 9")
        except AssertionError:
            raise AssertionError(f"diagnostics: {_latest_diag(diag_r, diags)}\n{node.log()}")
        after: list = []
        q.wait_until(lambda: after.extend(q.take_all(states_r)) or len(after) >= 1000,
                     what="1000 ticks after the rejected commands")
        logs: list = []
        q.wait_until(lambda: logs.extend(q.take_all(rosout_r)) or
                     [m for m in logs if m.level == 30 and "rejected" in m.msg],
                     what="the rejected-command warning on /rosout")
        assert node.alive(), node.log()

    # δ switched at an apex: before it 0.1219, from the apex on 0.13.
    new = [s for s in states if s.amplitude == 0.13]
    assert new, "amplitude command not followed"
    first_new = q.stamp_ns(new[0].header)
    before = [s for s in states if q.stamp_ns(s.header) < first_new]
    assert before and all(s.amplitude == q.DELTA for s in before)
    assert all(s.amplitude == 0.13 for s in states if q.stamp_ns(s.header) >= first_new)
    apexes = [q.stamp_ns(e.header) for e in events if e.kind == q.APEX]
    last_before = max(q.stamp_ns(s.header) for s in before)
    assert any(last_before < a <= first_new for a in apexes), "δ changed away from an apex"
    assert new[0].phase == 0, "the switch happens in flight"
    # Without regulation the commanded speed is the speed of the fixed δ's limit cycle.
    v013 = states[-1].commanded_speed
    assert 5.5 < v013 < 6.5, v013
    assert abs(float(d["commanded_speed"]) - v013) < 1e-4
    assert d["speed_regulation"] == "off"
    # Rejected ones never reached the model: δ stays 0.13, no regulation.
    assert all(s.amplitude == 0.13 and s.commanded_speed == v013 for s in after)
    assert all(math.isfinite(s.amplitude) for s in after)
    warnings = [log for log in logs if log.level == 30 and "rejected" in log.msg]
    assert warnings, [log.msg for log in logs]


def _regulate(args: list[str], start_speed: float, target: float, max_strides: int, wait: float):
    """Commands `target` on cmd_vel; returns the apex speeds from the first regulated stride."""
    peer = q.Peer()
    states_r = peer.reader("gait_state", q.GaitState, q.qos_reliable(20000))
    diag_r = peer.reader("diagnostics", q.DiagnosticArray)
    vel_w = peer.writer("cmd_vel", q.Twist)
    amp_w = peer.writer("cmd_amplitude", q.Float64)
    with q.NodeProcess(args=args) as node:
        q.wait_until(lambda: states_r.take(N=1), 20, what="first gait_state")
        q.wait_until(lambda: vel_w.get_matched_subscriptions() and amp_w.get_matched_subscriptions(), 20,
                     what="command readers")
        q.take_all(states_r)
        vel_w.write(q.Twist(q.Vector3(target, 0, 0), q.Vector3(0, 0, 0)))
        states: list = []

        def settled():
            states.extend(q.take_all(states_r))
            apex = []
            for s in states:
                if s.commanded_speed == target and (not apex or s.last_apex_speed != apex[-1]):
                    apex.append(s.last_apex_speed)
            # Three apexes in a row within 1 % of the target.
            return len(apex) >= 3 and all(abs(v - target) <= 0.01 * target for v in apex[-3:])

        try:
            q.wait_until(settled, wait, what=f"last_apex_speed within 1 % of {target} m/s")
        except AssertionError:
            raise AssertionError(f"{[s.last_apex_speed for s in states[::100]]}\n{node.log()}")
        diags: list = []
        # /diagnostics is 1 Hz: the first window that has counted the three regulated apexes.
        d = q.wait_until(lambda: (lambda v: v if v.get("speed_regulation") == "on"
                                  and v.get("commanded_speed") == f"{target:.4f}"
                                  and int(v.get("regulated_strides", "0")) >= 3 else None)(
            _latest_diag(diag_r, diags)), what="diagnostics with regulation on and 3 regulated strides")
        # cmd_amplitude turns regulation off: δ fixed again from the next apex.
        amp_w.write(q.Float64(0.125))
        off: list = []
        q.wait_until(lambda: off.extend(q.take_all(states_r)) or (off and off[-1].amplitude == 0.125),
                     what="δ = 0.125 on gait_state")
        q.wait_until(lambda: off.extend(q.take_all(states_r)) or
                     len(off) - next(i for i, s in enumerate(off) if s.amplitude == 0.125) >= 1000,
                     what="1000 ticks at δ = 0.125")
        d_off = q.wait_until(lambda: (lambda v: v if v.get("speed_regulation") == "off" else None)(
            _latest_diag(diag_r, diags)), what="diagnostics with regulation off")
        assert node.alive(), node.log()

    assert abs(float(d["actual_speed"]) - target) <= 0.01 * target, d
    assert int(d["regulated_strides"]) >= 3, d
    assert d_off["rejected_commands"] == "0", d_off
    # Before the command took effect the gait ran its start cycle; δ changes only in flight (at
    # apexes), and from the first change on the commanded speed is the target.
    first = next(i for i, s in enumerate(states) if s.amplitude != states[0].amplitude)
    assert all(s.commanded_speed == target for s in states[first:])
    for a, b in zip(states, states[1:]):
        if a.amplitude != b.amplitude:
            assert b.phase == 0, "δ changed outside flight"
    apex = []
    for s in states[first:]:
        if not apex or s.last_apex_speed != apex[-1]:
            apex.append(s.last_apex_speed)
    # apex[0] is the apex where regulation began (still the start cycle's speed).
    assert abs(apex[0] - start_speed) < 0.02, apex
    approach = next(i for i, v in enumerate(apex) if abs(v - target) <= 0.01 * target)
    sign = 1.0 if target > start_speed else -1.0
    assert all(sign * (b - a) > 0 for a, b in zip(apex[:approach], apex[1:approach + 1])), apex
    assert all(sign * (v - target) <= 0.02 * target for v in apex), apex
    assert approach <= max_strides, (approach, apex)
    print(f"\n{args}: {start_speed} → {target} m/s: {approach} strides to 1 %; apex speeds {apex[:10]}")
    # Regulation off: δ = 0.125 after the next apex, and constant.
    assert off and off[-1].amplitude == 0.125, [s.amplitude for s in off[::100]]
    k = next(i for i, s in enumerate(off) if s.amplitude == 0.125)
    assert all(s.amplitude == 0.125 for s in off[k:])
    return apex


def test_cmd_vel_regulates_speed_at_the_marathon_regulation():
    # The default gait (ε = 5): limit cycle 5.463 m/s; slowing to 5.0 m/s takes a few strides.
    _regulate([], 5.4632, 5.0, 10, 2 * q.WAIT)


def test_cmd_vel_regulates_speed_at_strong_regulation():
    # ε = 50: limit cycle 5.489 m/s at δ = 0.1219; settles within 6 strides.
    _regulate(["--ros-args", "-p", "energy_regulation:=50"], 5.4886, 5.0, 6, 2 * q.WAIT)


def test_command_flood_keeps_the_loop_rate():
    peer = q.Peer()
    diag_r = peer.reader("diagnostics", q.DiagnosticArray, q.qos_reliable(100))
    states_r = peer.reader("gait_state", q.GaitState, q.qos_reliable(100))
    vel_w = peer.writer("cmd_vel", q.Twist, q.qos_reliable(100))
    with q.NodeProcess() as node:
        q.wait_until(lambda: states_r.take(N=1), 20, what="first gait_state")
        q.wait_until(lambda: vel_w.get_matched_subscriptions(), 20, what="cmd_vel reader")
        q.take_all(diag_r)
        sent = 0
        period = 1e-4  # 10 kHz
        t0 = time.monotonic()
        next_t = t0
        diags = []
        while time.monotonic() - t0 < 10.0:
            # Alternate valid and invalid speeds.
            v = 3.0 + (sent % 10) * 0.1 if sent % 2 == 0 else -1.0
            vel_w.write(q.Twist(q.Vector3(v, 0, 0), q.Vector3(0, 0, 0)))
            sent += 1
            next_t += period
            if sent % 1000 == 0:
                diags.extend(q.take_all(diag_r))
                q.take_all(states_r)
            delay = next_t - time.monotonic()
            if delay > 0:
                time.sleep(delay)
        # The window that ends after the flood, too.
        n = len(diags)
        q.wait_until(lambda: diags.extend(q.take_all(diag_r)) or len(diags) > n, what="diagnostics after the flood")
        assert node.alive(), node.log()
        node.stop()
        summary = node.summary
    # How many commands a second this peer manages is its own speed (a benchmark figure); what
    # the flood must not do is lose ticks: the loop runs every tick, each to its own t_k (late
    # ones are caught up), so the run is contiguous, nothing is dropped, and its mean rate is
    # 1 kHz up to the end effects of the run. How evenly the ticks come on a loaded 2-core
    # machine is wall-clock timing, measured by benches/node_timing.sh (1 s windows, jitter
    # percentiles), not asserted here.
    q.assert_diagnostics_at_1hz(diags, at_least=8)
    assert all(q.diag_values(d)["dropped_samples"] == "0" for d in diags), diags[-1]
    assert summary is not None
    assert summary["contiguous"], summary
    assert summary["sample_drops"] == 0, summary
    assert abs(summary["mean_rate_hz"] - 1000.0) < 10.0, summary
    assert summary["rejected_commands"] > 1000, summary
