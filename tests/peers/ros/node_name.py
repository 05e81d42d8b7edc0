"""The node's name, in one place for every peer test here (rclpy and Cyclone alike).

Issue 12 renames the node to "quartic_gait_node", the name the parameter files, launch files and
bag metadata already use: switching the tests is the one edit of NODE_NAME below.
"""

NODE_NAME = "quartic_gait"
NAMESPACE = "/"


def fqn(name: str = NODE_NAME, namespace: str = NAMESPACE) -> str:
    """Fully qualified node name, as rcl forms it."""
    return f"{namespace.rstrip('/')}/{name}"


def logger_name(name: str = NODE_NAME, namespace: str = NAMESPACE) -> str:
    """rcl's logger name of a node: the namespace with '.' for '/', then the name."""
    ns = namespace.strip("/").replace("/", ".")
    return f"{ns}.{name}" if ns else name
