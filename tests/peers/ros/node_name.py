"""The node's name, in one place for every peer test here (rclpy and Cyclone alike).

The node's default name, which the parameter files, launch files and bag metadata use too.
"""

NODE_NAME = "quartic_gait_node"
NAMESPACE = "/"


def fqn(name: str = NODE_NAME, namespace: str = NAMESPACE) -> str:
    """Fully qualified node name, as rcl forms it."""
    return f"{namespace.rstrip('/')}/{name}"


def logger_name(name: str = NODE_NAME, namespace: str = NAMESPACE) -> str:
    """rcl's logger name of a node: the namespace with '.' for '/', then the name."""
    ns = namespace.strip("/").replace("/", ".")
    return f"{ns}.{name}" if ns else name
