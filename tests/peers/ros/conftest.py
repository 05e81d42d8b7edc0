"""pytest setup of the rclpy (and Cyclone parameter-service) peer tests.

Marker `pending(reason)`: the test checks behaviour that issue 12 asks of the node and that the
node does not have yet. By default such a test runs as a non-strict xfail (XFAIL while the node
lacks it, XPASS once it has it: then remove the marker). With QG_RUN_PENDING=1 the marker is
ignored and the test must pass, which is how the node work is checked against a real rclpy client.
"""

import os

import pytest

RUN_PENDING = os.environ.get("QG_RUN_PENDING") == "1"


def pytest_configure(config):
    # lark (under rosidl) imports the deprecated sre_parse: not ours to fix.
    config.addinivalue_line("filterwarnings", "ignore::DeprecationWarning")
    config.addinivalue_line(
        "markers",
        "pending(reason): node behaviour asked for by issue 12 and not implemented yet "
        "(xfail unless QG_RUN_PENDING=1)",
    )


def pytest_collection_modifyitems(config, items):
    if RUN_PENDING:
        return
    for item in items:
        m = item.get_closest_marker("pending")
        if m is not None:
            reason = m.args[0] if m.args else m.kwargs.get("reason", "pending node work")
            item.add_marker(pytest.mark.xfail(reason=f"pending: {reason}", strict=False))


@pytest.fixture
def peer():
    """An rclpy peer on the test domain, closed after the test."""
    import rosqg

    p = rosqg.Peer()
    try:
        yield p
    finally:
        p.close()
