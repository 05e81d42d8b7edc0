"""The peer commands the node and sees the gait follow; bad commands never reach the model.

- cmd_amplitude sets δ, effective from the next apex (the leg force stays continuous);
- cmd_vel's speed is stored and reported (the speed controller is a later issue: δ unchanged);
- NaN, inf, negative, out-of-range speeds and δ ≤ α are rejected, counted in /diagnostics and
  warned about on /rosout;
- a 10 kHz command flood for 10 s leaves the loop rate within spec.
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
    rosout_r = peer.reader("rosout", q.Log, q.qos_reliable(1000))
    vel_w = peer.writer("cmd_vel", q.Twist)
    amp_w = peer.writer("cmd_amplitude", q.Float64)
    with q.NodeProcess() as node:
        q.wait_until(lambda: states_r.take(N=1), 20, what="first gait_state")
        # Wait until the node's command readers match our writers.
        q.wait_until(lambda: vel_w.get_matched_subscriptions() and amp_w.get_matched_subscriptions(), 20,
                     what="command readers")
        q.take_all(states_r)
        q.take_all(events_r)

        amp_w.write(q.Float64(0.13))
        vel_w.write(q.Twist(q.Vector3(4.0, 0, 0), q.Vector3(0, 0, 0)))
        states = q.collect(states_r, 2.5)
        events = q.collect(events_r, 0.1)
        # Bad commands.
        for v in (math.nan, math.inf, -1.0, 100.0):
            vel_w.write(q.Twist(q.Vector3(v, 0, 0), q.Vector3(0, 0, 0)))
        for d in (0.01, math.nan, -0.2, q.ALPHA):
            amp_w.write(q.Float64(d))
        diags: list = []
        try:
            d = q.wait_until(lambda: (lambda v: v if v.get("rejected_commands") == "8" else None)(
                _latest_diag(diag_r, diags)), 10, what="rejected_commands = 8")
        except AssertionError:
            raise AssertionError(f"diagnostics: {_latest_diag(diag_r, diags)}\n{node.log()}")
        after = q.collect(states_r, 1.0)
        logs = q.collect(rosout_r, 0.5)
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
    # cmd_vel: stored and reported; δ is not changed by it (no speed controller yet).
    assert states[-1].commanded_speed == 4.0
    assert float(d["commanded_speed"]) == 4.0
    # Rejected ones never reached the model.
    assert all(s.amplitude == 0.13 and s.commanded_speed == 4.0 for s in after)
    assert all(math.isfinite(s.amplitude) for s in after)
    warnings = [log for log in logs if log.level == 30 and "rejected" in log.msg]
    assert warnings, [log.msg for log in logs]


def test_command_flood_keeps_the_loop_rate():
    peer = q.Peer()
    diag_r = peer.reader("diagnostics", q.DiagnosticArray)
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
        elapsed = time.monotonic() - t0
        diags.extend(q.collect(diag_r, 1.5))
        assert node.alive(), node.log()
        node.stop()
        summary = node.summary
    assert sent / elapsed > 5000, f"the peer managed only {sent / elapsed:.0f} commands/s"
    rates = [float(q.diag_values(d)["rate_hz_achieved"]) for d in diags]
    assert len(rates) >= 8
    # Each 1 s window within 1 % of 1 kHz; the whole run within 0.1 %.
    assert all(abs(r - 1000.0) < 10.0 for r in rates[1:]), rates
    assert summary is not None
    assert summary["contiguous"], summary
    assert abs(summary["mean_rate_hz"] - 1000.0) < 1.0, summary
    assert summary["rejected_commands"] > 1000, summary
