"""The parameter services in rmw_cyclonedds_cpp's request layout, from the Cyclone DDS Python peer
(the DDS of rmw_cyclonedds_cpp; there is no rmw_cyclonedds wheel for rclpy on PyPI).

rmw_cyclonedds_cpp puts a 16-byte header in front of every request and reply payload
(serdata.hpp, `cdds_request_header_t { uint64_t guid; int64_t seq; }`) and the server echoes it
in the reply; rmw_fastrtps_cpp carries the request identity in the inline QoS instead and has no
header (ros2-client's ServiceMapping::Cyclone and ::Enhanced). The node serves the Cyclone layout
when started with RMW_IMPLEMENTATION=rmw_cyclonedds_cpp, as an rcl node on Cyclone would.

Run by tests/node_rclpy.rs with the Cyclone venv (.venv) and PYTHONPATH=tests/peers:tests/peers/ros.
"""

from dataclasses import dataclass

import pytest

import qg_peer as q
import node_name as names

GUID = 0x1122334455667788  # a client id as rmw_cyclonedds_cpp writes it (the writer's iid)


@dataclass
class GetParametersRequestC(q.IdlStruct, typename=q.dds("rcl_interfaces", "GetParameters_Request", "srv")):
    guid: q.t.uint64
    seq: q.t.int64
    names: q.t.sequence[str]


@dataclass
class GetParametersResponseC(q.IdlStruct, typename=q.dds("rcl_interfaces", "GetParameters_Response", "srv")):
    guid: q.t.uint64
    seq: q.t.int64
    values: q.t.sequence[q.ParameterValue]


@dataclass
class SetParametersRequestC(q.IdlStruct, typename=q.dds("rcl_interfaces", "SetParameters_Request", "srv")):
    guid: q.t.uint64
    seq: q.t.int64
    parameters: q.t.sequence[q.Parameter]


@dataclass
class SetParametersResponseC(q.IdlStruct, typename=q.dds("rcl_interfaces", "SetParameters_Response", "srv")):
    guid: q.t.uint64
    seq: q.t.int64
    results: q.t.sequence[q.SetParametersResult]


@dataclass
class ListParametersRequestC(q.IdlStruct, typename=q.dds("rcl_interfaces", "ListParameters_Request", "srv")):
    guid: q.t.uint64
    seq: q.t.int64
    prefixes: q.t.sequence[str]
    depth: q.t.uint64


@dataclass
class ListParametersResponseC(q.IdlStruct, typename=q.dds("rcl_interfaces", "ListParameters_Response", "srv")):
    guid: q.t.uint64
    seq: q.t.int64
    result: q.ListParametersResult


class CycloneService:
    """One service client in the rmw_cyclonedds_cpp layout (rq/<node>/<srv>Request, rr/…Reply)."""

    def __init__(self, peer: q.Peer, node: str, name: str, req, resp):
        self.w = q.DataWriter(peer.dp, q.Topic(peer.dp, f"rq{node}/{name}Request", req), qos=q.qos_reliable())
        self.r = q.DataReader(peer.dp, q.Topic(peer.dp, f"rr{node}/{name}Reply", resp), qos=q.qos_reliable())
        self.name = name
        self.seq = 0

    def ready(self):
        return self.w.get_matched_subscriptions() and self.r.get_matched_publications()

    def call(self, make, timeout: float = 10.0):
        """Sends make(guid, seq), under a new seq at each resend (`q.resend_until`); returns the
        reply that echoes the latest header (replies to earlier seqs are ignored)."""
        def send():
            self.seq += 1
            self.w.write(make(GUID, self.seq))

        q.take_all(self.r)
        got = q.resend_until(send, lambda: [x for x in q.take_all(self.r) if (x.guid, x.seq) == (GUID, self.seq)],
                             timeout, what=f"{self.name} reply echoing the Cyclone request header")
        return got[-1]


def test_parameter_services_in_the_cyclone_layout():
    node_fqn = names.fqn()
    peer = q.Peer()
    get = CycloneService(peer, node_fqn, "get_parameters", GetParametersRequestC, GetParametersResponseC)
    set_ = CycloneService(peer, node_fqn, "set_parameters", SetParametersRequestC, SetParametersResponseC)
    lst = CycloneService(peer, node_fqn, "list_parameters", ListParametersRequestC, ListParametersResponseC)
    with q.NodeProcess(env={"RMW_IMPLEMENTATION": "rmw_cyclonedds_cpp"}) as node:
        q.wait_until(lambda: all(s.ready() for s in (get, set_, lst)), 30, what="parameter services")
        r = get.call(lambda g, s: GetParametersRequestC(g, s, ["amplitude", "world_frame"]))
        assert [v.type for v in r.values] == [3, 4], r
        assert r.values[0].double_value == q.DELTA and r.values[1].string_value == "odom"

        names_ = lst.call(lambda g, s: ListParametersRequestC(g, s, [], 0)).result.names
        assert "amplitude" in names_ and "rate_hz" in names_, names_

        r = set_.call(lambda g, s: SetParametersRequestC(g, s, [q.Parameter("amplitude", q.pdouble(0.01))]))
        assert not r.results[0].successful and "α" in r.results[0].reason, r
        r = set_.call(lambda g, s: SetParametersRequestC(g, s, [q.Parameter("amplitude", q.pdouble(0.125))]))
        assert r.results[0].successful, r
        r = get.call(lambda g, s: GetParametersRequestC(g, s, ["amplitude"]))
        assert r.values[0].double_value == 0.125
        assert node.alive(), node.log()
        log = node.log()
    # The layout in force is said at start-up (on /rosout and stderr).
    assert "cyclone" in log.lower(), log


def test_default_layout_is_still_fast_dds():
    """Without RMW_IMPLEMENTATION (or with rmw_fastrtps_cpp) the layout stays Enhanced: a request
    without header is answered (what tests/peers/node_params.py does in full)."""
    node_fqn = names.fqn()
    for env in ({}, {"RMW_IMPLEMENTATION": "rmw_fastrtps_cpp"}):
        peer = q.Peer()  # a new participant each time: the stopped node's endpoints linger
        w = q.DataWriter(peer.dp, q.Topic(peer.dp, f"rq{node_fqn}/get_parametersRequest", q.GetParametersRequest),
                         qos=q.qos_reliable())
        rd = q.DataReader(peer.dp, q.Topic(peer.dp, f"rr{node_fqn}/get_parametersReply", q.GetParametersResponse),
                          qos=q.qos_reliable())
        with q.NodeProcess(env=env) as node:
            q.wait_until(lambda: w.get_matched_subscriptions() and rd.get_matched_publications(), 30,
                         what="get_parameters")
            q.take_all(rd)
            got = q.resend_until(lambda: w.write(q.GetParametersRequest(["amplitude"])),
                                 lambda: q.take_all(rd), 10, what="get_parameters reply")
            assert got[-1].values[0].double_value == q.DELTA
            assert node.alive(), node.log()
        del w, rd
        peer.close()
