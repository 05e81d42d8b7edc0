"""REP-2011 type hashes by rosbags' independent implementation.

stdin:  {"msg_dir": "<path of msg/>", "types": ["std_msgs/msg/Header", ...]}
stdout: {"hashes": {"std_msgs/msg/Header": "RIHS01_...", ...}}
Standard types come from rosbags' own ROS 2 Jazzy store, ours from msg/*.msg.
"""

from _common import read_request, reply, typestore_with_ours


def main():
    req = read_request()
    store = typestore_with_ours(req['msg_dir'])
    reply({'hashes': {t: store.hash_rihs01(t) for t in req['types']}})


if __name__ == '__main__':
    main()
