"""Parameter files (`--ros-args --params-file`), read back through the parameter services: the
node's block applies (under its name, the wildcards as rcl), and a file with no block for the
node says so instead of being silently ignored."""

import re
import tempfile
from pathlib import Path

import pytest

import rosqg as r

MARATHON = r.ROOT / "params" / "marathon.yaml"


def _changed_copy(tmp: Path, key: str | None = None) -> Path:
    """params/marathon.yaml with amplitude 0.125 (and its block renamed to `key`)."""
    text = MARATHON.read_text()
    assert "amplitude: 0.1219" in text
    text = text.replace("amplitude: 0.1219", "amplitude: 0.125")
    if key is not None:
        text = re.sub(r"^quartic_gait_node:", f"{key}:", text, flags=re.M)
    path = tmp / "params.yaml"
    path.write_text(text)
    return path


def _other_nodes(peer):
    return [(n, ns) for n, ns in peer.nodes() if n != peer.node.get_name()]


def _read_back(peer, name, ns):
    p = r.Params(peer, r.fqn(name, ns))
    p.ready()
    return p.get("amplitude", "mass")[0]


def test_params_file_applied_to_the_block_of_the_nodes_name(peer):
    """Today's node name differs from the file's block (issue 12): remapped to the file's
    name, the block applies."""
    with tempfile.TemporaryDirectory() as tmp:
        path = _changed_copy(Path(tmp))
        key = r.params_file_blocks(path)[0]
        args = ["--ros-args", "-r", f"__node:={key}", "--params-file", str(path)]
        with r.NodeProcess(args=args) as node:
            r.wait_until(lambda: (key, "/") in peer.nodes(), 30, what=f"node {key}")
            assert _read_back(peer, key, "/") == [0.125, r.MASS]
            assert node.alive(), node.log()


def test_params_file_wildcard_block_applies(peer):
    with tempfile.TemporaryDirectory() as tmp:
        path = _changed_copy(Path(tmp), key="/**")
        with r.NodeProcess(args=["--ros-args", "--params-file", str(path)]) as node:
            r.wait_until(lambda: _other_nodes(peer), 30, what="the node")
            name, ns = _other_nodes(peer)[0]
            assert _read_back(peer, name, ns) == [0.125, r.MASS]
            assert node.alive(), node.log()


def test_params_file_applied_under_the_default_name(peer):
    from quartic_gait.msg import GaitState

    states = peer.subscribe(GaitState, "gait_state", r.reliable(100))
    with tempfile.TemporaryDirectory() as tmp:
        path = _changed_copy(Path(tmp))
        with r.NodeProcess(args=["--ros-args", "--params-file", str(path)]) as node:
            r.wait_until(lambda: _other_nodes(peer), 30, what="the node")
            name, ns = _other_nodes(peer)[0]
            assert (name, ns) == (r.NODE_NAME, "/")
            assert _read_back(peer, name, ns) == [0.125, r.MASS]
            r.wait_until(lambda: states.count(), what="gait_state")
            assert {s.amplitude for s in states.take()} == {0.125}
            assert node.alive(), node.log()


def test_params_file_without_a_block_for_the_node_warns(peer):
    from rcl_interfaces.msg import Log

    logs = peer.subscribe(Log, "/rosout", r.reliable(1000, transient_local=True))
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "other.yaml"
        path.write_text("other_node:\n  ros__parameters:\n    amplitude: 0.125\n"
                        "/robot/quartic_gait_node:\n  ros__parameters:\n    mass: 60.0\n")
        with r.NodeProcess(args=["--ros-args", "--params-file", str(path)]) as node:
            r.wait_until(lambda: _other_nodes(peer), 30, what="the node")
            name, ns = _other_nodes(peer)[0]
            assert _read_back(peer, name, ns) == [r.DELTA, r.MASS]

            def warned():
                lines = [m.msg for m in logs.peek() if m.level >= 30] + \
                        [ln for ln in node.log().splitlines() if "WARN" in ln]
                return [m for m in lines if "other_node" in m and "/robot/quartic_gait_node" in m]

            try:
                r.wait_until(warned, what="a warning naming the file's blocks")
            except AssertionError:
                raise AssertionError(f"no such warning; node output:\n{node.log()[-2000:]}")
            assert node.alive(), node.log()
