#!/usr/bin/env python3
"""Runs issue 17's acceptance scenarios for the 3-D monopod through ROS 2 and writes the tables.

Each scenario is one ``run_anchor.py --robot monopod3d`` (the node and the anchor in a private
network namespace), one at a time (two cores), in lock-step at ``--realtime-factor 0`` (the
result does not depend on the pace). Reports go to ``results/ros3d/<name>.json`` (not
committed), the tables to ``results/ros_summary3d.md`` (pasted into NOTES.md and README.md).

    acceptance_ros3d.py --node-bin PATH [--ros-build DIR] [--only NAME ...]

Run it with the ROS venv's Python (rclpy, mujoco; see README.md).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)

from anchor_node3d import YAW_ACCEL  # noqa: E402

CIRCLE_T = 2 * math.pi / 0.5     # one circle at 0.5 rad/s [s]
T_TURN = 3.0                     # the turns start here [s]


def t(x: float) -> str:
    return f"{x:.6f}"


# The node ramps the yaw rate at YAW_ACCEL (0.5 rad/s²): a ramp from ψ̇0 to ψ̇1 turns the heading
# as a step at its midpoint, |ψ̇1 − ψ̇0|/2a after the command. A figure-8 of two full circles of
# the ramped command: the reversal commanded early by the difference of the two midpoints, the
# end late by it.
RAMP_MID_TURN = 0.5 / (2 * YAW_ACCEL)         # 0 → ±0.5 rad/s
RAMP_MID_REVERSAL = 1.0 / (2 * YAW_ACCEL)     # +0.5 → −0.5 rad/s


def scenarios() -> dict[str, list[str]]:
    t1, t2 = T_TURN + CIRCLE_T, T_TURN + 2 * CIRCLE_T
    # The figure-8 of the ramped command (above).
    f1 = T_TURN + RAMP_MID_TURN + CIRCLE_T - RAMP_MID_REVERSAL
    f2 = f1 + RAMP_MID_REVERSAL + CIRCLE_T - RAMP_MID_TURN
    fig8 = ["--cmd-vel", "0:5.0", f"{T_TURN}:5.0:0:0.5", f"{t(f1)}:5.0:0:-0.5", f"{t(f2)}:5.0:0:0"]
    at5 = ["--start-speed", "5.0"]
    s = {
        # 300 strides at 5.46 m/s (the robot's stride is 0.367 s).
        "straight": ["--sim-seconds", "112"],
        "circles": [*at5, "--sim-seconds", t(T_TURN + 3 * CIRCLE_T + 1.0),
                    "--cmd-vel", "0:5.0", f"{T_TURN}:5.0:0:0.5"],
        "circles_cw": [*at5, "--sim-seconds", t(T_TURN + 3 * CIRCLE_T + 1.0),
                       "--cmd-vel", "0:5.0", f"{T_TURN}:5.0:0:-0.5"],
        "figure8": [*at5, "--sim-seconds", t(f2 + 3.0), *fig8],
        # The same with the commands one circle apart (the ramps leave the path open).
        "figure8_command_times": [*at5, "--sim-seconds", t(t2 + 3.0),
                                  "--cmd-vel", "0:5.0", f"{T_TURN}:5.0:0:0.5",
                                  f"{t(t1)}:5.0:0:-0.5", f"{t(t2)}:5.0:0:0"],
        "speed_turn": [*at5, "--sim-seconds", t(T_TURN + 3 * CIRCLE_T),
                       "--cmd-vel", "0:5.0", f"{T_TURN}:5.0:0:0.5", f"{t(t1)}:5.8:0:0.5"],
        "pushes": [*at5, "--sim-seconds", "30", "--cmd-vel", "0:5.0",
                   "--push", "8:0:15", "18:15:0"],
        # Beyond the template's limit at 5 m/s: the node clips the command to it.
        "limit": [*at5, "--sim-seconds", t(T_TURN + 8.0 + 1.3 * 2 * math.pi / 0.571),
                  "--cmd-vel", "0:5.0", f"{T_TURN}:5.0:0:0.8"],
        "figure8_force": ["--control", "force", *at5, "--sim-seconds", t(f2 + 3.0), *fig8],
        # Bad Twists during a turn: NaN speed, infinite yaw rate, 5 rad/s yaw rate.
        "bad_twists": [*at5, "--sim-seconds", "20", "--cmd-vel", "0:5.0", f"{T_TURN}:5.0:0:0.5",
                       "--bad-twist", "8:nan:0.5", "11:inf:0.5", "14:limit:0.5"],
        # A turning command to a node in planar mode: rejected, the robot runs straight.
        "planar_rejects_turn": [*at5, "--sim-seconds", "12", "--cmd-vel", "0:5.0",
                                f"{T_TURN}:5.0:0:0.5", "--node-param", "planar:=true"],
    }
    return s


def pct(x, nd=2):
    return "–" if x is None else f"{100 * x:.{nd}f} %"


def circles_text(seg: dict) -> str:
    out = []
    for c in seg.get("circles_of_shaped_command", []):
        e = c.get("yaw_rate_error")
        out.append(f"{c['yaw_rate']:+.4f} rad/s ({pct(e) if e is not None else '–'} of the "
                   f"ramped command's {c.get('commanded_mean_yaw_rate', math.nan):+.4f}),"
                   f" R {c['radius']:.2f} m ({pct(c['radius'] / c['commanded_radius'] - 1, 1)}),"
                   f" v {c['mean_speed']:.3f} m/s")
    return "; ".join(out)


def write_summary(rows: dict, path: str):
    L = ["# 3-D monopod through ROS 2 (run_anchor.py --robot monopod3d; quartic_gait_node + "
         "anchor_node3d.py)", "",
         "Impedance control unless noted, `feedback: speed` (force mode: `resync`), ε = 30, "
         "μ = 0.493, k_I = 0.05; the node's heading controller (gain 0.7, yaw-rate ramp "
         "0.5 rad/s²). Circles: windows of one full turn from the command's time shifted by half "
         "the ramp (anchor_report3d.py).", "",
         "| scenario | fell | strides | max roll / pitch | speed within 2 % after (strides), "
         "per segment | circles (mean yaw rate, radius) | other | node CPU / anchor CPU per "
         "sim s |", "|---|---|---|---|---|---|---|---|"]
    for n, r in rows.items():
        s = r["summary"]
        fall = f"yes, {r['fall_time']:.1f} s ({r['fall_reason']})" if r["fell"] else "no"
        segs = s.get("segments", [])
        settle = ", ".join(f"{sg['commanded_speed']:.1f}/{sg['commanded_yaw_rate']:+.2f}: "
                           f"{sg['settle_strides']}" for sg in segs)
        circ = " / ".join(filter(None, (circles_text(sg) for sg in segs)))
        if "as_followed" in s:
            circ += " — as followed (clipped): " + " / ".join(
                filter(None, (circles_text(sg) for sg in s["as_followed"])))
        other = []
        if "max_abs_heading_deviation_deg" in s:
            other.append(f"heading within {s['max_abs_heading_deviation_deg']:.3f}° of the start,"
                         f" lateral drift {100 * s['lateral_drift_m']:.2f} cm")
        if "turns_closure_m" in s:
            pc = s.get("path_closure_m")
            other.append(f"{s['turns_closure_m']:.2f} m from its start when the turns end"
                         + (f", its path back within {pc:.2f} m of it" if pc is not None else ""))
        for p in s.get("pushes", []):
            other.append(f"push {p['impulse']} N·s: heading error max "
                         f"{p['max_heading_error_deg']:.2f}°, within 5° after "
                         f"{p['strides_until_within_5deg']} strides, speed dev max "
                         f"{pct(p['max_speed_dev'], 1)}")
        d = r["node_diagnostics"]
        if r["bad_twists"]["windows"] or n.startswith("planar") or n == "limit":
            nf = sum(r["outputs"]["non_finite"].values())
            other.append(f"bad Twists sent {r['bad_twists']['sent']}; node rejected "
                         f"{d.get('rejected_commands')}, clipped {d.get('clipped_commands')}, "
                         f"yaw rate followed {d.get('commanded_yaw_rate')}; /rosout warnings "
                         f"{r['outputs']['received']['rosout_warn']}; non-finite published {nf}")
        cpu = r.get("cpu", {})
        c = (f"{cpu['node_s_per_sim_s']:.2f} / {cpu['anchor_s_per_sim_s']:.2f} s"
             if cpu.get("node_s_per_sim_s") is not None else "–")
        L.append(f"| {n} | {fall} | {s['strides']} | {s.get('max_roll_deg', 0):.1f}° / "
                 f"{s.get('max_pitch_deg', 0):.1f}° | {settle} | {circ or '–'} | "
                 f"{'; '.join(other) or '–'} | {c} |")
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")
    print("\n".join(L))


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--node-bin", default=os.path.join(ROOT, "target/release/quartic_gait_node"))
    ap.add_argument("--ros-build", default=os.environ.get(
        "QG_ROS_BUILD", os.path.join(ROOT, ".venv-ros-build")))
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    ap.add_argument("--summary-only", action="store_true",
                    help="re-write the tables from the reports already in results/ros3d/")
    a = ap.parse_args()
    rdir = os.path.join(a.out, "ros3d")
    os.makedirs(rdir, exist_ok=True)
    rows = {}
    for name, args in scenarios().items():
        path = os.path.join(rdir, f"{name}.json")
        if not a.summary_only and not (a.only and name not in a.only):
            cmd = [sys.executable, os.path.join(HERE, "run_anchor.py"), "--robot", "monopod3d",
                   *args, "--realtime-factor", "0", "--report", path,
                   "--figure", os.path.join(rdir, f"{name}.png"), "--node-bin", a.node_bin,
                   "--ros-build", a.ros_build, "--quiet"]
            t0 = time.monotonic()
            p = subprocess.run(cmd)
            print(f"{name}: exit {p.returncode}, {time.monotonic() - t0:.0f} s wall", flush=True)
        if os.path.exists(path):
            with open(path) as f:
                rows[name] = json.load(f)
            # The tables from the stored strides with this checkout's metrics.
            from anchor_report3d import resummarise
            rows[name]["summary"] = resummarise(rows[name])
    write_summary(rows, os.path.join(a.out, "ros_summary3d.md"))


if __name__ == "__main__":
    main()
