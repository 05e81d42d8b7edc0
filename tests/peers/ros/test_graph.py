"""The ROS graph as rclpy (rcl + rmw_fastrtps_cpp) sees the node: its name and namespace (also
remapped with __node/__ns), its topics and services with their types, which endpoints belong to
it, and /clock with exactly one type."""

import pytest

import rosqg as r

PUBLISHED = {
    "leg_force": "geometry_msgs/msg/WrenchStamped",
    "com_odom": "nav_msgs/msg/Odometry",
    "gait_state": "quartic_gait/msg/GaitState",
    "gait_events": "quartic_gait/msg/GaitEvent",
}
PUBLISHED_ABSOLUTE = {
    "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
    "/rosout": "rcl_interfaces/msg/Log",
    "/parameter_events": "rcl_interfaces/msg/ParameterEvent",
}
SUBSCRIBED = {
    "cmd_vel": "geometry_msgs/msg/Twist",
    "cmd_amplitude": "std_msgs/msg/Float64",
}
PARAMETER_SERVICES = {
    "describe_parameters": "rcl_interfaces/srv/DescribeParameters",
    "get_parameter_types": "rcl_interfaces/srv/GetParameterTypes",
    "get_parameters": "rcl_interfaces/srv/GetParameters",
    "list_parameters": "rcl_interfaces/srv/ListParameters",
    "set_parameters": "rcl_interfaces/srv/SetParameters",
    "set_parameters_atomically": "rcl_interfaces/srv/SetParametersAtomically",
}


def _check_graph(peer: r.Peer, name: str, ns: str):
    base = ns.rstrip("/")
    r.wait_until(lambda: (name, ns) in peer.nodes(), 30, what=f"node {name!r} in {ns!r}")

    def complete():
        topics = peer.topics()
        services = peer.services()
        want_t = {f"{base}/{t}": ty for t, ty in {**PUBLISHED, **SUBSCRIBED}.items()}
        want_t.update(PUBLISHED_ABSOLUTE)
        want_s = {f"{r.fqn(name, ns)}/{s}": ty for s, ty in PARAMETER_SERVICES.items()}
        return all(topics.get(t) == [ty] for t, ty in want_t.items()) and \
            all(services.get(s) == [ty] for s, ty in want_s.items())

    try:
        r.wait_until(complete, what="every topic and parameter service of the node")
    except AssertionError:
        raise AssertionError(f"topics {peer.topics()}\nservices {peer.services()}")

    # The endpoints belong to the node (rmw_dds_common's ros_discovery_info, which can reach
    # rcl after the endpoints themselves: until then their node is _NODE_NAME_UNKNOWN_).
    def owned():
        return all([(i.node_name, i.node_namespace)
                    for i in peer.node.get_publishers_info_by_topic(f"{base}/{t}")] == [(name, ns)]
                   for t in PUBLISHED) and \
            all((name, ns) in [(i.node_name, i.node_namespace)
                               for i in peer.node.get_subscriptions_info_by_topic(f"{base}/{t}")]
                for t in SUBSCRIBED)

    try:
        r.wait_until(owned, what="the node's name on its endpoints")
    except AssertionError:
        pass  # the assertions below say which
    for t in PUBLISHED:
        infos = peer.node.get_publishers_info_by_topic(f"{base}/{t}")
        assert [(i.node_name, i.node_namespace) for i in infos] == [(name, ns)], (t, infos)
        assert infos[0].topic_type == PUBLISHED[t]
    for t in SUBSCRIBED:
        infos = peer.node.get_subscriptions_info_by_topic(f"{base}/{t}")
        assert (name, ns) in [(i.node_name, i.node_namespace) for i in infos], (t, infos)
    names = peer.node.get_publisher_names_and_types_by_node(name, ns)
    assert (f"{base}/gait_state", [PUBLISHED["gait_state"]]) in names, names


def test_node_found_under_its_name_and_namespace(peer):
    with r.NodeProcess() as node:
        _check_graph(peer, r.NODE_NAME, "/")
        # Its parameter services answer under its name.
        assert r.Params(peer).get1("rate_hz") == r.RATE_HZ
        assert node.alive(), node.log()


def test_node_found_with_node_and_namespace_remaps(peer):
    name, ns = "gait_probe", "/robot/left"
    with r.NodeProcess(args=["--ros-args", "-r", f"__node:={name}", "-r", f"__ns:={ns}"]) as node:
        _check_graph(peer, name, ns)
        assert (r.NODE_NAME, "/") not in peer.nodes()
        assert r.Params(peer, r.fqn(name, ns)).get1("amplitude") == r.DELTA
        assert node.alive(), node.log()


def test_clock_has_exactly_one_type(peer):
    """ros2-client's Spinner used to add a /clock reader typed builtin_interfaces/msg/Time
    (vendor/ros2-client patch): with a real /clock publisher on the graph there must be one type."""
    from rosgraph_msgs.msg import Clock

    clock_pub = peer.publisher(Clock, "/clock", r.best_effort(1))
    with r.NodeProcess() as node:
        r.wait_until(lambda: (r.NODE_NAME, "/") in peer.nodes(), 30, what="the node")
        r.wait_until(lambda: any((s.node_name, s.node_namespace) == (r.NODE_NAME, "/")
                                 for s in peer.node.get_subscriptions_info_by_topic("/clock")),
                     what="the node's /clock subscription")
        r.wait_until(lambda: clock_pub.get_subscription_count() >= 1, what="our /clock matched")
        topics = peer.topics()
        assert topics["/clock"] == ["rosgraph_msgs/msg/Clock"], topics["/clock"]
        subs = peer.node.get_subscriptions_info_by_topic("/clock")
        assert {s.topic_type for s in subs} == {"rosgraph_msgs/msg/Clock"}, subs
        assert any((s.node_name, s.node_namespace) == (r.NODE_NAME, "/") for s in subs), subs
        assert node.alive(), node.log()


def test_default_name_is_the_name_the_parameter_files_use(peer):
    files = [r.ROOT / "params" / "marathon.yaml", r.ROOT / "params" / "table1.yaml"]
    blocks = {b for f in files for b in r.params_file_blocks(f)}
    assert blocks == {"quartic_gait_node"}, blocks
    with r.NodeProcess() as node:
        r.wait_until(lambda: ("quartic_gait_node", "/") in peer.nodes(), 20,
                     what="a node named quartic_gait_node")
        assert node.alive(), node.log()
    # The tests' one name constant follows (rosqg.NODE_NAME).
    assert r.NODE_NAME == "quartic_gait_node"
