"""Benchmark peer: receives gait_state for SECONDS and reports stamp-to-receive latency.

The stamp is the tick time t_k, so the latency includes the loop's wake-up lateness plus the
compute, hand-off, publish and DDS delivery: an upper bound of publish-to-receive. The samples
received per second are this peer's rate, a benchmark figure (the peer tests assert stamps).
    node_bench_peer.py SECONDS   (prints one JSON line)
"""

import json
import sys
import time

import qg_peer as q


def main():
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 30.0
    peer = q.Peer()
    r = peer.reader("gait_state", q.GaitState, q.qos_reliable(5000))
    q.wait_until(lambda: r.take(N=1), 30, what="first gait_state")
    lat = []
    n = 0
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        got = q.take_all(r)
        now = time.time_ns()
        for s in got:
            lat.append(now - q.stamp_ns(s.header))
        n += len(got)
        time.sleep(0.0002)
    lat.sort()
    out = {"received": n, "received_per_s": n / seconds}
    if lat:
        out.update({
            "latency_p50_us": lat[len(lat) // 2] / 1e3,
            "latency_p99_us": lat[int(len(lat) * 0.99)] / 1e3,
        })
    print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()
