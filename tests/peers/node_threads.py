"""The node's threads and their scheduling: with `realtime_priority` and `dds_realtime_priority`
the loop (qg-rt) runs SCHED_FIFO at its priority, the DDS side (RustDDS's threads, the
publishing thread qg-pub, the main thread that takes commands, the spinner's executor) at the
lower one, the worker (qg-lc, Newton shooting) at the default policy; the node still publishes
every tick. A DDS priority at or above the loop's stops the node with exit code 2.

Read from /proc/<pid>/task: each thread's name and its policy and priority as the kernel has them.
"""

import os
import subprocess

import pytest

import qg_peer as q

LOOP, DDS = 80, 60


def fifo_allowed() -> bool:
    return subprocess.run(["chrt", "-f", "1", "true"], capture_output=True).returncode == 0


def threads(pid: int) -> dict[str, list[tuple[int, int]]]:
    """Thread name → [(policy, priority)] for every thread of `pid`."""
    out: dict[str, list[tuple[int, int]]] = {}
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            name = open(f"/proc/{pid}/task/{tid}/comm").read().strip()
            policy = os.sched_getscheduler(int(tid))
            prio = os.sched_getparam(int(tid)).sched_priority
        except (OSError, ProcessLookupError):
            continue  # a thread that ended meanwhile
        out.setdefault(name, []).append((policy, prio))
    return out


@pytest.mark.skipif(not fifo_allowed(), reason="SCHED_FIFO not permitted here (no CAP_SYS_NICE or rtprio limit)")
def test_the_dds_side_runs_below_the_loop_and_the_worker_at_normal_priority():
    peer = q.Peer()
    r = peer.reader("gait_state", q.GaitState, q.qos_reliable(5000))
    args = ["--ros-args", "-p", f"realtime_priority:={LOOP}", "-p", f"dds_realtime_priority:={DDS}"]
    with q.NodeProcess(args=args) as node:
        got: list = []
        q.wait_until(lambda: got.extend(q.take_all(r)) or len(got) >= 1000, 30, what="1000 ticks")
        t = threads(node.proc.pid)
        fifo, other = os.SCHED_FIFO, os.SCHED_OTHER
        assert t.get("qg-rt") == [(fifo, LOOP)], t
        assert t.get("qg-pub") == [(fifo, DDS)], t
        assert t.get("qg-lc") == [(other, 0)], t
        dds = [v for name, vs in t.items() if name.startswith("RustDDS") for v in vs]
        # The participant's event loop and its discovery thread.
        assert len(dds) >= 2 and all(v == (fifo, DDS) for v in dds), t
        main = t.get(os.path.basename(q.node_binary())[:15])
        assert main == [(fifo, DDS)], t
        # Nothing of the node's is above the loop, or real-time beside it at another priority.
        assert all(v in ((fifo, LOOP), (fifo, DDS), (other, 0)) for vs in t.values() for v in vs), t
        q.assert_ticks_received([q.stamp_ns(s.header) for s in got], what="gait_state with the DDS side at SCHED_FIFO")
        assert "at SCHED_FIFO 60, below the loop's 80" in node.log(), node.log()
    assert node.summary is not None and node.summary["contiguous"], node.log()


def test_a_dds_priority_not_below_the_loops_is_refused():
    for loop, dds in ((LOOP, LOOP), (0, DDS)):
        code, out = q.run_node_to_exit(
            ["--ros-args", "-p", f"dds_realtime_priority:={dds}", "-p", f"realtime_priority:={loop}"])
        assert code == 2, out
        assert "dds_realtime_priority" in out and "must be below the loop's" in out, out
