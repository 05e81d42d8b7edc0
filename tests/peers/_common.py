"""Shared helpers of the Python peers: a rosbags Jazzy typestore with our .msg files registered."""

import json
import sys
from pathlib import Path

from rosbags.typesys import Stores, get_types_from_msg, get_typestore

PACKAGE = 'quartic_gait'


def typestore_with_ours(msg_dir):
    """The ROS 2 Jazzy typestore of rosbags plus every msg/*.msg of our package."""
    store = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for path in sorted(Path(msg_dir).glob('*.msg')):
        types.update(get_types_from_msg(path.read_text(), f'{PACKAGE}/msg/{path.stem}'))
    store.register(types)
    return store


def read_request():
    """The JSON request on stdin."""
    return json.load(sys.stdin)


def reply(obj):
    """Writes the JSON reply on stdout."""
    json.dump(obj, sys.stdout)
    sys.stdout.write('\n')
