#!/usr/bin/env python3
"""Runs the acceptance scenarios of issue 13 through ROS 2 and writes the measured tables.

Each scenario is one ``run_anchor.py`` (the node and the anchor in a private network namespace),
one at a time (two cores). Reports go to ``results/ros/<name>.json`` (not committed), the tables
to ``results/ros_summary.md`` (pasted into NOTES.md and README.md).

    acceptance_ros.py --node-bin PATH [--ros-build DIR] [--only NAME ...] [--realtime-factor R]

Run it with the ROS venv's Python (rclpy, mujoco; see README.md).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

COMMANDS = ["30:5.0", "60:5.8", "90:4.6"]
X_STEP = "100"   # the floor steps sit 100 m down the track (about 18 s in)
T_PUSH = "20"    # the push comes at the first apex after 20 s
BAD_ODOM = ["10:2:nan", "16:2:stale", "22:2:frame", "28:2:mixed"]


def scenarios() -> dict[str, list[str]]:
    s = {}
    for fb in ("speed", "resync"):
        imp = ["--control", "impedance", "--feedback", fb]
        s[f"marathon_impedance_{fb}"] = [*imp, "--sim-seconds", "112"]
        s[f"commands_impedance_{fb}"] = [*imp, "--sim-seconds", "120", "--cmd-vel", *COMMANDS]
        s[f"step_down_impedance_{fb}"] = [*imp, "--sim-seconds", "40", "--step", f"{X_STEP}:-0.05"]
        s[f"step_up_impedance_{fb}"] = [*imp, "--sim-seconds", "40", "--step", f"{X_STEP}:0.03"]
        s[f"push_impedance_{fb}"] = [*imp, "--sim-seconds", "40", "--push", f"{T_PUSH}:15"]
    s["commands_impedance_none"] = ["--control", "impedance", "--feedback", "none",
                                    "--sim-seconds", "120", "--cmd-vel", *COMMANDS]
    frc = ["--control", "force", "--feedback", "resync"]
    s["marathon_force"] = [*frc, "--sim-seconds", "112"]
    s["commands_force"] = [*frc, "--sim-seconds", "120", "--cmd-vel", *COMMANDS]
    s["step_down_force"] = [*frc, "--sim-seconds", "40", "--step", f"{X_STEP}:-0.05"]
    s["step_up_force"] = [*frc, "--sim-seconds", "40", "--step", f"{X_STEP}:0.03"]
    s["push_force"] = [*frc, "--sim-seconds", "40", "--push", f"{T_PUSH}:15"]
    s["bad_odom_speed"] = ["--control", "impedance", "--feedback", "speed", "--sim-seconds", "40",
                           "--inject-bad-odom", *BAD_ODOM]
    s["realtime_1x"] = ["--control", "impedance", "--feedback", "speed", "--sim-seconds", "60",
                        "--realtime-factor", "1"]
    return s


def pct(x, nd=2):
    return "–" if x is None else f"{100 * x:.{nd}f} %"


def write_summary(rows: dict, path: str):
    L = ["# Acceptance through ROS 2 (run_anchor.py; quartic_gait_node + anchor_node.py)", "",
         "| scenario | fell | strides | max \\|pitch\\| | realtime factor (target) | "
         "node CPU / anchor CPU per sim s |", "|---|---|---|---|---|---|"]
    for n, r in rows.items():
        s = r["summary"]
        fall = f"yes, {r['fall_time']:.1f} s ({r['fall_reason']})" if r["fell"] else "no"
        tgt = r["realtime_factor_target"]
        cpu = r.get("cpu", {})
        c = (f"{cpu['node_s_per_sim_s']:.2f} / {cpu['anchor_s_per_sim_s']:.2f} s"
             if cpu.get("node_s_per_sim_s") is not None else "–")
        L.append(f"| {n} | {fall} | {s['strides']} | {s['max_pitch_deg']:.1f}° | "
                 f"{r['realtime_factor']:.2f} ({'max' if tgt == 0 else tgt}) | {c} |")
    L += ["", "Speed segments (robot's measured apex speed vs cmd_vel):", "",
          "| scenario | v_c [m/s] | strides | within 2 % after (strides) | RMS err last 10 | "
          "mean last 10 [m/s] |", "|---|---|---|---|---|---|"]
    for n, r in rows.items():
        if not (n.startswith("commands") or n.startswith("marathon")):
            continue
        for sg in r["summary"]["segments"]:
            L.append(f"| {n} | {sg['commanded']:.3f} | {sg['strides']} | {sg['settle_strides']} | "
                     f"{pct(sg['rms_last10'])} | {sg['mean_speed_last10']:.3f} |")
    L += ["", "Robot vs template per stride (first stride left out; the template stride paired "
          "by touchdown):", "",
          "| scenario | contact time: max diff (share ≤ 10 %) | period | peak leg force | "
          "CoM height RMS: max (mean) | unpaired |", "|---|---|---|---|---|---|"]
    for n, r in rows.items():
        tc = r["summary"]["template"]

        def cell(k):
            v = tc[k]
            return "–" if v["max_rel"] is None else \
                f"{pct(v['max_rel'], 1)} ({pct(v['within_10pct'], 0)})"
        z = tc["com_height_rms"]
        zc = "–" if z["max"] is None else f"{100 * z['max']:.2f} cm ({100 * z['mean']:.2f} cm)"
        L.append(f"| {n} | {cell('contact_time')} | {cell('period')} | "
                 f"{cell('peak_leg_force')} | {zc} | {tc['contact_time']['missing']} |")
    L += ["", "Recoveries (strides from the disturbed stride until the apex speed stays within "
          "2 % of the command; largest deviation):", "",
          "| scenario | strides to 2 % | largest deviation |", "|---|---|---|"]
    for n, r in rows.items():
        s = r["summary"]
        for rc in ([s["recovery_push"]] if "recovery_push" in s else []) + \
                s.get("recovery_steps", []):
            L.append(f"| {n} | {rc.get('strides_to_2pct')} | {pct(rc.get('max_dev'), 1)} |")
    L += ["", "Bad input (measured_odom replaced by NaN / 200 ms stale / frame `map` / mixed "
          "for 2 s each):", "", "| scenario | sent bad (nan, stale, frame) | node counted "
          "(non_finite, stale, wrong_frame) | rosout warnings | non-finite values published | "
          "node alive | fell |", "|---|---|---|---|---|---|---|"]
    for n, r in rows.items():
        b = r["bad_odom"]
        if not b["windows"]:
            continue
        d = r["node_diagnostics"]
        nf = sum(r["outputs"]["non_finite"].values())
        got = sum(r["outputs"]["received"][k]
                  for k in ("gait_state", "gait_events", "leg_force", "com_odom"))
        L.append(f"| {n} | {b['sent']['nan']}, {b['sent']['stale']}, {b['sent']['frame']} | "
                 f"{d.get('measured_rejected_non_finite')}, {d.get('measured_rejected_stale')}, "
                 f"{d.get('measured_rejected_wrong_frame')} | "
                 f"{r['outputs']['received']['rosout_warn']} | {nf} of "
                 f"{got} messages | {r['node']['alive_at_end']} | {r['fell']} |")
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
    ap.add_argument("--realtime-factor", default="0",
                    help="for every scenario but realtime_1x (0 = as fast as possible)")
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    ap.add_argument("--summary-only", action="store_true",
                    help="re-write the tables from the reports already in results/ros/")
    a = ap.parse_args()
    rdir = os.path.join(a.out, "ros")
    os.makedirs(rdir, exist_ok=True)
    rows = {}
    for name, args in scenarios().items():
        if a.only and name not in a.only:
            continue
        path = os.path.join(rdir, f"{name}.json")
        if not a.summary_only:
            if "--realtime-factor" not in args:
                args = [*args, "--realtime-factor", a.realtime_factor]
            cmd = [sys.executable, os.path.join(HERE, "run_anchor.py"), *args, "--report", path,
                   "--node-bin", a.node_bin, "--ros-build", a.ros_build, "--quiet"]
            t0 = time.monotonic()
            p = subprocess.run(cmd)
            print(f"{name}: exit {p.returncode}, {time.monotonic() - t0:.0f} s wall", flush=True)
        if os.path.exists(path):
            with open(path) as f:
                rows[name] = json.load(f)
    if a.only is None or a.summary_only:
        write_summary(rows, os.path.join(a.out, "ros_summary.md"))


if __name__ == "__main__":
    main()
