"""Parameter services: get / set / list / describe, in the Fast DDS request layout (the node's
default; ros/cyclone_params.py covers the rmw_cyclonedds_cpp layout).

A rejected set says why; read-only parameters refuse run-time changes; an accepted model
parameter reaches the gait at the next apex.
"""

import qg_peer as q

NODE = "quartic_gait_node"


class Service:
    def __init__(self, peer: q.Peer, name: str, req, resp):
        base = name[0].upper() + name[1:]
        self.w = q.DataWriter(peer.dp, q.Topic(peer.dp, f"rq/{NODE}/{name}Request", req), qos=q.qos_reliable())
        self.r = q.DataReader(peer.dp, q.Topic(peer.dp, f"rr/{NODE}/{name}Reply", resp), qos=q.qos_reliable())
        self.name = base

        self.answered = False

    def ready(self):
        return self.w.get_matched_subscriptions() and self.r.get_matched_publications()

    def call(self, request, timeout: float = q.WAIT):
        """Until this service has answered once, the request is sent again every 3 s
        (`q.resend_until`: the node's reply writer may not have matched our reader yet, and a
        reply written before that is lost); then once. The Fast DDS layout has no request id
        in the payload, so a resend is only ever for a reply that has not come at all."""
        q.take_all(self.r)
        if self.answered:
            self.w.write(request)
            got = q.wait_until(lambda: q.take_all(self.r), timeout, what=f"{self.name} reply")
        else:
            got = q.resend_until(lambda: self.w.write(request), lambda: q.take_all(self.r), timeout,
                                 every=3.0, what=f"{self.name} reply")
            self.answered = True
        return got[-1]


def test_parameter_services():
    peer = q.Peer()
    get = Service(peer, "get_parameters", q.GetParametersRequest, q.GetParametersResponse)
    set_ = Service(peer, "set_parameters", q.SetParametersRequest, q.SetParametersResponse)
    lst = Service(peer, "list_parameters", q.ListParametersRequest, q.ListParametersResponse)
    desc = Service(peer, "describe_parameters", q.DescribeParametersRequest, q.DescribeParametersResponse)
    states_r = peer.reader("gait_state", q.GaitState, q.qos_reliable(5000))
    with q.NodeProcess() as node:
        q.wait_until(lambda: all(s.ready() for s in (get, set_, lst, desc)), 30, what="parameter services")

        names = lst.call(q.ListParametersRequest([], 0)).result.names
        for n in ("mass", "leg_length", "stiffness", "energy_regulation", "amplitude", "vbla_mu", "gravity",
                  "rate_hz", "world_frame", "use_sim_time", "min_speed", "max_speed", "realtime_priority",
                  "lock_memory", "publish_tf"):
            assert n in names, names

        values = get.call(q.GetParametersRequest(["amplitude", "rate_hz", "world_frame"])).values
        assert values[0].type == 3 and values[0].double_value == q.DELTA
        assert values[1].double_value == 1000.0
        assert values[2].type == 4 and values[2].string_value == "odom"

        d = desc.call(q.DescribeParametersRequest(["amplitude"])).descriptors
        assert d[0].name == "amplitude" and d[0].type == 3

        r = set_.call(q.SetParametersRequest([q.Parameter("amplitude", q.pdouble(0.01))])).results
        assert not r[0].successful and "α" in r[0].reason, r
        r = set_.call(q.SetParametersRequest([q.Parameter("rate_hz", q.pdouble(500.0))])).results
        assert not r[0].successful and "read-only" in r[0].reason, r
        r = set_.call(q.SetParametersRequest([q.Parameter("max_speed", q.pdouble(0.1))])).results
        assert not r[0].successful and "min_speed" in r[0].reason, r

        q.take_all(states_r)
        r = set_.call(q.SetParametersRequest([q.Parameter("amplitude", q.pdouble(0.125))])).results
        assert r[0].successful, r
        # From the next apex on the gait runs δ = 0.125, and keeps it.
        states: list = []
        q.wait_until(lambda: states.extend(q.take_all(states_r)) or
                     [s for s in states if s.amplitude == 0.125][1000:], what="1000 ticks at δ = 0.125")
        assert get.call(q.GetParametersRequest(["amplitude"])).values[0].double_value == 0.125
        assert node.alive(), node.log()
    k = next(i for i, s in enumerate(states) if s.amplitude == 0.125)
    assert all(s.amplitude == 0.125 for s in states[k:])
