"""Commands from rclpy publishers change the gait as the README ("Commands") says:
- cmd_amplitude (std_msgs/Float64) sets δ from the next apex, in flight; regulation off, and
  commanded_speed is the speed of that δ's limit cycle;
- cmd_vel (geometry_msgs/Twist, linear.x) turns speed regulation by δ on: commanded_speed is the
  target and the apex speed settles within 1 % in a few strides; cmd_amplitude turns it off;
- NaN, inf, negative and out-of-range commands are rejected, counted in /diagnostics, never
  reach the model."""

import math

import rosqg as r


def _diag(diags):
    msgs = diags.peek()
    if not msgs:
        return {}
    return {kv.key: kv.value for s in msgs[-1].status for kv in s.values}


# The loop rate of this test's node. Commands act at apexes and the model runs exactly to each
# tick whatever the rate, so the gait is the same as at 1 kHz; a tenth of the samples keeps a
# loaded machine's rclpy executor (a few hundred messages a second) from falling behind.
RATE_HZ = 100


def test_commands_change_the_gait_as_documented(peer):
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import Twist, Vector3
    from quartic_gait.msg import GaitEvent, GaitState
    from std_msgs.msg import Float64

    # Deep enough that a peer behind the node loses nothing.
    states = peer.subscribe(GaitState, "gait_state", r.reliable(10000))
    events = peer.subscribe(GaitEvent, "gait_events", r.reliable(1000, transient_local=True))
    diags = peer.subscribe(DiagnosticArray, "/diagnostics", r.reliable(100))
    vel = peer.publisher(Twist, "cmd_vel")
    amp = peer.publisher(Float64, "cmd_amplitude")
    with r.NodeProcess(args=["--ros-args", "-p", f"rate_hz:={RATE_HZ}"]) as node:
        r.wait_until(lambda: states.count() and vel.get_subscription_count()
                     and amp.get_subscription_count(), what="gait_state and the command readers")
        states.take()
        events.take()

        # Every step waits for the change on the node's own stamped values (under load this
        # peer receives them seconds late, never out of order), then checks where it happened.
        # 1. cmd_amplitude: δ = 0.13 from the next apex; the commanded speed becomes the speed of
        #    δ = 0.13's limit cycle (the worker's, a few ticks to a stride later).
        amp.publish(Float64(data=0.13))
        r.wait_until(lambda: (lambda s: s and s[-1].amplitude == 0.13 and 5.5 < s[-1].commanded_speed < 6.5)(
            states.peek()), what="δ = 0.13 and its limit cycle's speed on gait_state")
        s1 = states.take()
        first = next(i for i, s in enumerate(s1) if s.amplitude == 0.13)
        assert first > 0 and all(s.amplitude == r.DELTA for s in s1[:first])
        assert all(s.amplitude == 0.13 for s in s1[first:])
        assert s1[first].phase == r.FLIGHT, "δ changed outside flight"
        t_switch = r.stamp_ns(s1[first].header.stamp)
        t_before = r.stamp_ns(s1[first - 1].header.stamp)
        r.wait_until(lambda: events.peek() and r.stamp_ns(events.peek()[-1].header.stamp) >= t_before,
                     what="the events up to the switch")
        e1 = events.take()
        assert any(e.kind == r.APEX and t_before < r.stamp_ns(e.header.stamp) <= t_switch for e in e1), \
            "δ changed away from an apex"
        v013 = s1[-1].commanded_speed
        r.wait_until(lambda: _diag(diags).get("speed_regulation") == "off", what="diagnostics")

        # 2. cmd_vel: regulation to 5.0 m/s; the apex speed within 1 % in at most 10 strides.
        target = 5.0
        vel.publish(Twist(linear=Vector3(x=target)))
        apex: list = []
        seen: list = []

        def settled():
            for s in states.take():
                seen.append(s)
                if s.commanded_speed == target and (not apex or s.last_apex_speed != apex[-1]):
                    apex.append(s.last_apex_speed)
            return len(apex) >= 3 and all(abs(v - target) <= 0.01 * target for v in apex[-3:])

        try:
            r.wait_until(settled, 60, what=f"apex speed within 1 % of {target} m/s")
        except AssertionError:
            raise AssertionError(f"apex speeds {apex}\n{node.log()[-3000:]}")
        reached = next(i for i, v in enumerate(apex) if abs(v - target) <= 0.01 * target)
        assert reached <= 10, apex
        assert all(s.commanded_speed == target for s in seen[-RATE_HZ:])
        r.wait_until(lambda: _diag(diags).get("speed_regulation") == "on", what="regulation on")
        assert _diag(diags)["commanded_speed"] == f"{target:.4f}"

        # 3. cmd_amplitude turns regulation off: δ fixed again from the next apex, and the
        #    commanded speed that of its limit cycle.
        amp.publish(Float64(data=0.125))
        r.wait_until(lambda: _diag(diags).get("speed_regulation") == "off", what="regulation off")
        r.wait_until(lambda: (lambda s: s and s[-1].amplitude == 0.125 and s[-1].commanded_speed != target)(
            states.peek()), what="δ = 0.125 and its limit cycle's speed on gait_state")
        s3 = states.take()
        k = next(i for i, s in enumerate(s3) if s.amplitude == 0.125)
        assert all(s.amplitude == 0.125 for s in s3[k:]), "δ = 0.125 did not stay"
        v0125 = s3[-1].commanded_speed

        # 4. Bad commands: rejected and counted, the gait unchanged.
        before = int(_diag(diags)["rejected_commands"])
        for v in (math.nan, math.inf, -1.0, 100.0):
            vel.publish(Twist(linear=Vector3(x=v)))
        for d in (math.nan, -0.2, 0.01):
            amp.publish(Float64(data=d))
        r.wait_until(lambda: int(_diag(diags).get("rejected_commands", "0")) == before + 7,
                     what="7 more rejected commands")
        states.take()
        r.wait_count(states, RATE_HZ, what="gait_state after the rejected commands")
        s4 = states.take()
        assert all(s.amplitude == 0.125 and s.commanded_speed == v0125 for s in s4)
        assert node.alive(), node.log()
