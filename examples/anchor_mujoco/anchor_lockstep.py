"""The anchor's lock-step with the node, shared by the planar and the 3-D anchor.

The anchor owns simulated time; before a step at sim time t it waits (bounded by
``node_timeout`` of wall time) until the node's latest ``gait_state`` is stamped ≥ t −
``max_lag``; after each millisecond of sim time it paces itself to ``realtime_factor`` × wall
time (0: as fast as both processes can go) and, every 50 ms of wall time, reads the node's side
topics: ``/diagnostics`` (kept), ``leg_force`` and ``com_odom`` (counted and checked for
non-finite values), ``/rosout`` warnings. What the run does with ``gait_state`` and
``gait_events`` is the anchor's own (``take_node_output``, ``latest_time``).
"""
from __future__ import annotations

import math
import time


class NodeSilent(RuntimeError):
    """The template node stopped answering (no gait_state within the timeout)."""


def diag_values(msg) -> dict:
    """The key/values of the node's status in a DiagnosticArray."""
    out = {}
    for st in msg.status:
        for kv in st.values:
            out[kv.key] = kv.value
        out["_level"] = int.from_bytes(st.level, "little") if isinstance(st.level, bytes) \
            else int(st.level)
        out["_message"] = st.message
    return out


def odom_floats(m) -> tuple:
    p, q, v, w = m.pose.pose.position, m.pose.pose.orientation, m.twist.twist.linear, \
        m.twist.twist.angular
    return (p.x, p.y, p.z, q.x, q.y, q.z, q.w, v.x, v.y, v.z, w.x, w.y, w.z)


def wrench_floats(m) -> tuple:
    f, t = m.wrench.force, m.wrench.torque
    return (f.x, f.y, f.z, t.x, t.y, t.z)


class Lockstep:
    """One run's coupling to the node (module docstring). ``take_node_output()`` reads what
    the node published; ``latest_time()`` is the sim time of its newest gait_state;
    ``sim_time()`` the anchor's."""

    def __init__(self, io, max_lag: float, node_timeout: float, realtime_factor: float,
                 take_node_output, latest_time, sim_time):
        self.io, self.max_lag, self.node_timeout = io, max_lag, node_timeout
        self.R = realtime_factor
        self.take_node_output, self.latest_time, self.sim_time = \
            take_node_output, latest_time, sim_time
        self.received = {"leg_force": 0, "com_odom": 0, "diagnostics": 0, "rosout_warn": 0}
        self.nonfinite = {"leg_force": 0, "com_odom": 0}
        self.rosout_warnings: list[str] = []
        self.diags: list[dict] = []
        self.waits, self.wait_wall, self.behind_max = 0, 0.0, 0.0
        self.wall0 = time.perf_counter()
        self.wall_side = self.wall0

    def wait(self, t: float):
        """Reads the node's output; waits (bounded) while it is more than max_lag behind t."""
        self.take_node_output()
        if self.latest_time() >= t - self.max_lag - 1e-9:
            return
        w0 = time.perf_counter()
        self.waits += 1
        while self.latest_time() < t - self.max_lag - 1e-9:
            time.sleep(0.00005)
            self.take_node_output()
            if time.perf_counter() - w0 > self.node_timeout:
                raise NodeSilent(f"no gait_state for sim time {t - self.max_lag:.4f} s within "
                                 f"{self.node_timeout} s (last {self.latest_time():.4f} s)")
        self.wait_wall += time.perf_counter() - w0

    def pace(self, t_new: float):
        """After a millisecond of sim time: /clock goes out evenly (not in bursts the node would
        have to catch up on), and the side topics are read every 50 ms of wall time."""
        now = time.perf_counter()
        if self.R > 0.0:
            ahead = t_new / self.R - (now - self.wall0)
            if ahead > 0.0002:
                time.sleep(ahead)
            else:
                self.behind_max = max(self.behind_max, -ahead * self.R)
        if now - self.wall_side > 0.05:
            self.take_side_topics()
            self.wall_side = now

    def take_side_topics(self):
        io = self.io
        wall_now = time.perf_counter() - self.wall0
        for d in io.take(io.diag_sub):
            self.received["diagnostics"] += 1
            dv = diag_values(d)
            dv["_wall"], dv["_sim"] = wall_now, self.sim_time()
            self.diags.append(dv)
        for name, conv in (("leg_force", wrench_floats), ("com_odom", odom_floats)):
            sub = io.extra_subs.get(name)
            if sub is None:
                continue
            for m in io.take(sub):
                self.received[name] += 1
                if not all(math.isfinite(v) for v in conv(m)):
                    self.nonfinite[name] += 1
        sub = io.extra_subs.get("rosout")
        if sub is not None:
            for m in io.take(sub):
                lvl = int.from_bytes(m.level, "little") if isinstance(m.level, bytes) \
                    else int(m.level)
                if lvl >= 30:  # WARN and above
                    self.received["rosout_warn"] += 1
                    if len(self.rosout_warnings) < 20:
                        self.rosout_warnings.append(m.msg)

    def finish(self, error) -> float:
        """The node's last diagnostics (1 Hz on its wall clock) and the events of its last
        ticks, bounded; returns the run's wall time."""
        wall = time.perf_counter() - self.wall0
        end = time.monotonic() + (1.5 if error is None else 0.2)
        n_diag = self.received["diagnostics"]
        while time.monotonic() < end and self.received["diagnostics"] == n_diag:
            self.take_node_output()
            self.take_side_topics()
            time.sleep(0.02)
        self.take_node_output()
        return wall

    def result(self, cfg_max_lag: float) -> dict:
        """The keys every anchor's result has for the coupling."""
        return dict(realtime_factor_target=self.R, behind_max_s=self.behind_max,
                    lockstep=dict(max_lag_s=cfg_max_lag, waits=self.waits,
                                  wall_waiting_s=self.wait_wall),
                    rosout_warnings=self.rosout_warnings, diagnostics=self.diags)
