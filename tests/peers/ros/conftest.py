"""pytest setup of the rclpy (and Cyclone parameter-service) peer tests."""

import pytest


def pytest_configure(config):
    # lark (under rosidl) imports the deprecated sre_parse: not ours to fix.
    config.addinivalue_line("filterwarnings", "ignore::DeprecationWarning")


@pytest.fixture
def peer():
    """An rclpy peer on the test domain, closed after the test."""
    import rosqg

    p = rosqg.Peer()
    try:
        yield p
    finally:
        p.close()
