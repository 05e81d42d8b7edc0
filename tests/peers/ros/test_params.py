"""Parameters as `ros2 param` does them: the rcl_interfaces services (list, get, get types,
describe, set, set atomically) called from rclpy clients with rosidl's request types, values
parsed the way `ros2 param set` parses its argument, and /parameter_events after a set."""

import time

import pytest

import rosqg as r

DOUBLE, STRING, BOOL, INTEGER, NOT_SET = 3, 4, 1, 2, 0


def _amplitudes(states):
    return {s.amplitude for s in states.take()}


def test_list_get_types_describe(peer):
    with r.NodeProcess() as node:
        p = r.Params(peer)
        p.ready()
        names = set(p.list().names)
        assert set(r.MODEL_PARAMETERS + r.NODE_PARAMETERS) <= names, names
        # Prefix filter as `ros2 param list --param-prefixes` sends it.
        assert set(p.list(prefixes=["max_speed"]).names) == {"max_speed"}

        values, raw = p.get("amplitude", "world_frame", "rate_hz", "use_sim_time", "realtime_priority")
        assert values == [r.DELTA, "odom", r.RATE_HZ, False, 0]
        assert [v.type for v in raw] == [DOUBLE, STRING, DOUBLE, BOOL, INTEGER]
        assert [v.type for v in p.get("no_such_parameter")[1]] == [NOT_SET]
        model = p.get(*r.MODEL_PARAMETERS)[0]
        assert model == [r.MASS, r.LEG, r.STIFFNESS, r.EPSILON, r.DELTA, r.MU, r.GRAVITY]

        assert p.types("amplitude", "world_frame", "use_sim_time", "realtime_priority", "nope") == \
            [DOUBLE, STRING, BOOL, INTEGER, NOT_SET]
        d = p.describe("amplitude", "world_frame", "publish_tf")
        assert [(x.name, x.type) for x in d] == [("amplitude", DOUBLE), ("world_frame", STRING),
                                                  ("publish_tf", BOOL)]
        assert node.alive(), node.log()


def test_set_valid_and_invalid_with_reasons(peer):
    from quartic_gait.msg import GaitState

    states = peer.subscribe(GaitState, "gait_state", r.reliable(10))  # the latest values
    with r.NodeProcess() as node:
        p = r.Params(peer)
        p.ready()
        r.wait_until(lambda: states.count(), what="gait_state")

        # Invalid: each refused with its reason, nothing changes.
        bad = {
            "amplitude": (("yaml", "0.01"), "α"),           # δ ≤ α = g·m/k
            "rate_hz": (("yaml", "500.0"), "read-only"),     # start-up only
            "max_speed": (("yaml", "0.1"), "min_speed"),     # below min_speed
            "mass": (("yaml", "-1.0"), "mass"),
        }
        for name, (value, why) in bad.items():
            res = p.set(**{name: value})
            assert len(res) == 1 and not res[0].successful, (name, res)
            assert why in res[0].reason, (name, res[0].reason)
        # A wrong type (`ros2 param set … amplitude abc` sends a string) and an undeclared name.
        res = p.set(amplitude=("yaml", "abc"))
        assert not res[0].successful and res[0].reason, res
        res = p.set(no_such_parameter=1.0)
        assert not res[0].successful and res[0].reason, res
        assert p.get("amplitude", "rate_hz", "max_speed", "mass")[0] == [r.DELTA, r.RATE_HZ, 10.0, r.MASS]

        # Valid: accepted, read back, and the gait runs it from the next apex.
        res = p.set(amplitude=("yaml", "0.125"))
        assert res[0].successful, res
        assert p.get1("amplitude") == 0.125
        states.take()
        r.wait_until(lambda: 0.125 in _amplitudes(states), what="gait_state.amplitude = 0.125")

        # One request with several: each judged on its own (rcl's set_parameters).
        res = p.set(min_speed=("yaml", "1.0"), max_speed=("yaml", "0.5"))
        assert [x.successful for x in res] == [True, False], res
        assert p.get("min_speed", "max_speed")[0] == [1.0, 10.0]
        assert node.alive(), node.log()


def test_set_atomically_is_all_or_nothing(peer):
    with r.NodeProcess() as node:
        p = r.Params(peer)
        p.ready()
        res = p.set_atomically(amplitude=0.125, rate_hz=500.0)
        assert not res.successful and res.reason, res
        assert p.get("amplitude", "rate_hz")[0] == [r.DELTA, r.RATE_HZ]
        res = p.set_atomically(amplitude=0.13, min_speed=1.0)
        assert res.successful, res
        assert p.get("amplitude", "min_speed")[0] == [0.13, 1.0]
        # Judged as a whole: δ = 0.05 m is below α = g·m/k alone (0.0551 m) but not with k doubled
        # (0.0276 m), so the pair is accepted where either alone would not be.
        alone = p.set(amplitude=0.05)[0]
        assert not alone.successful and "α" in alone.reason, alone
        res = p.set_atomically(stiffness=2 * r.STIFFNESS, amplitude=0.07)
        assert res.successful, res
        assert p.get("stiffness", "amplitude")[0] == [2 * r.STIFFNESS, 0.07]
        # A pair the model cannot run (no limit cycle) applies neither.
        res = p.set_atomically(amplitude=0.125, energy_regulation=1e300)
        assert not res.successful and "no limit cycle" in res.reason, res
        assert p.get("amplitude", "energy_regulation")[0] == [0.07, r.EPSILON]
        assert node.alive(), node.log()


def test_parameter_events_after_a_set(peer):
    from rcl_interfaces.msg import ParameterEvent
    from rclpy.qos import qos_profile_parameter_events

    events = peer.subscribe(ParameterEvent, "/parameter_events", qos_profile_parameter_events)
    with r.NodeProcess() as node:
        p = r.Params(peer)
        p.ready()
        # The node's events that change a parameter (any it publishes at start-up declare them,
        # and may reach this peer late: they are not the set's).
        changes = lambda: [e for e in events.peek() if e.node == r.fqn() and e.changed_parameters]  # noqa: E731
        start = len(changes())
        assert p.set(amplitude=("yaml", "0.125"))[0].successful
        got = r.wait_until(lambda: changes()[start:], what="a ParameterEvent of the node")
        e = got[-1]
        changed = {c.name: c.value for c in e.changed_parameters}
        assert changed.keys() == {"amplitude"}, e
        assert changed["amplitude"].type == DOUBLE and changed["amplitude"].double_value == 0.125
        assert not e.new_parameters and not e.deleted_parameters
        assert abs(r.stamp_ns(e.stamp) * 1e-9 - time.time()) < r.WAIT, e.stamp
        # A refused set publishes nothing.
        n = len(changes())
        assert not p.set(amplitude=("yaml", "0.01"))[0].successful
        time.sleep(1.0)
        assert len(changes()) == n, changes()[n:]
        assert node.alive(), node.log()


def test_parameters_the_model_cannot_run_are_rejected(peer):
    from geometry_msgs.msg import Twist
    from quartic_gait.msg import GaitState

    states = peer.subscribe(GaitState, "gait_state", r.reliable(10))  # the latest values
    cmd_vel = peer.publisher(Twist, "cmd_vel")
    with r.NodeProcess() as node:
        p = r.Params(peer)
        p.ready()
        r.wait_until(lambda: states.count() and cmd_vel.get_subscription_count(),
                     what="gait_state and the cmd_vel reader")
        res = p.set(energy_regulation=("yaml", "1e300"))
        assert not res[0].successful and res[0].reason, res
        # get_parameters reports what the model runs.
        assert p.get1("energy_regulation") == r.EPSILON
        res = p.set_atomically(energy_regulation=1e300, amplitude=0.125)
        assert not res.successful and res.reason, res
        assert p.get("energy_regulation", "amplitude")[0] == [r.EPSILON, r.DELTA]
        time.sleep(1.5)
        assert {s.energy_regulation for s in states.take()} == {r.EPSILON}
        # And the node still follows commands (today every later cmd_vel is rejected).
        cmd_vel.publish(Twist(linear=r_vec(5.0)))
        r.wait_until(lambda: any(s.commanded_speed == 5.0 for s in states.take()),
                     what="cmd_vel 5.0 followed after the refused set")
        assert node.alive(), node.log()


def r_vec(x):
    from geometry_msgs.msg import Vector3

    return Vector3(x=float(x), y=0.0, z=0.0)


def test_world_frame_must_be_a_valid_frame_id(peer):
    from quartic_gait.msg import GaitState

    states = peer.subscribe(GaitState, "gait_state", r.reliable(10))  # the latest values
    with r.NodeProcess() as node:
        p = r.Params(peer)
        p.ready()
        # Too long, empty, whitespace or a leading '/' (tf2 refuses frame ids that start with one).
        for bad in ("x" * 10_000, "x" * 257, "", "base link", "odom\n", "/odom"):
            res = p.set(world_frame=bad)
            assert not res[0].successful and res[0].reason, (bad[:20], res)
        assert p.get1("world_frame") == "odom"
        ok = "f" * 256
        assert p.set(world_frame=ok)[0].successful
        assert p.set(world_frame="base_footprint")[0].successful
        states.take()
        r.wait_until(lambda: any(s.header.frame_id == "base_footprint" for s in states.take()),
                     what="the new frame on gait_state")
        assert node.alive(), node.log()
