#!/usr/bin/env python3
"""Runs the offline acceptance scenarios of issue 13 and writes the measured tables.

One process, one scenario at a time (the machine's two cores are shared). Each scenario's full
per-stride record goes to ``results/<name>.json`` (not committed), the tables to
``results/summary.md`` (pasted into NOTES.md).

    acceptance.py [--only NAME ...] [--eps 30] [--k-i 0.05]
"""
from __future__ import annotations

import argparse
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from offline_trial import (TrialConfig, run_trial, segment_metrics,  # noqa: E402
                           template_comparison)

COMMANDS = [(30.0, 5.0), (60.0, 5.8), (90.0, 4.6)]
X_STEP = 100.0   # the floor steps sit 100 m down the track (about 18 s in)
T_PUSH = 20.0    # the push comes at the first apex after 20 s


def scenarios():
    s = {}
    for ctl in ("impedance", "force"):
        s[f"marathon_{ctl}"] = dict(sim_seconds=112.0, control=ctl)
        s[f"commands_{ctl}"] = dict(sim_seconds=120.0, control=ctl, cmd_vel=COMMANDS)
        s[f"step_down_{ctl}"] = dict(sim_seconds=40.0, control=ctl, steps=[(X_STEP, -0.05)])
        s[f"step_up_{ctl}"] = dict(sim_seconds=40.0, control=ctl, steps=[(X_STEP, 0.03)])
        s[f"push_{ctl}"] = dict(sim_seconds=40.0, control=ctl, pushes=[(T_PUSH, 15.0)])
    s["commands_impedance_none"] = dict(sim_seconds=120.0, control="impedance",
                                        cmd_vel=COMMANDS, feedback="none")
    s["commands_force_none"] = dict(sim_seconds=120.0, control="force", cmd_vel=COMMANDS,
                                    feedback="none")
    return s


def recovery(res: dict, band: float = 0.02) -> dict | None:
    """Strides from the disturbance until the apex speed is within `band` of the command for
    the rest of the run, and the largest relative deviation after it."""
    cfg = res["config"]
    st = res["strides"]
    if cfg["steps"]:
        x_ev = cfg["steps"][0][0]
        i0 = next((i for i, r in enumerate(st) if r["x_apex"] >= x_ev), None)
    elif cfg["pushes"]:
        t_ev = cfg["pushes"][0][0]
        i0 = next((i for i, r in enumerate(st) if r["t_apex"] >= t_ev), None)
    else:
        return None
    if i0 is None:
        return dict(event_stride=None)
    err = [abs(r["apex_speed"] - r["commanded_speed"]) / r["commanded_speed"] for r in st[i0:]]
    back = None
    for k in range(len(err)):
        if all(e <= band for e in err[k:]):
            back = k
            break
    return dict(event_stride=i0, strides_to_2pct=back, max_dev=max(err), t_event=st[i0]["t_apex"])


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--eps", type=float, default=30.0)
    ap.add_argument("--k-i", type=float, default=0.05)
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = {}
    for name, kw in scenarios().items():
        if a.only and name not in a.only:
            continue
        cfg = TrialConfig(eps=a.eps, k_i=a.k_i, **kw)
        res = run_trial(cfg)
        res["summary"] = dict(segments=segment_metrics(res),
                              template=template_comparison(res), recovery=recovery(res))
        with open(os.path.join(a.out, f"{name}.json"), "w") as f:
            json.dump(res, f)
        rows[name] = res
        sm = res["summary"]
        print(f"{name}: fell={res['fell']} strides={len(res['strides'])} "
              f"{res['ms_wall_per_sim_second']:.0f} ms/sim-s recovery={sm['recovery']}",
              flush=True)
    write_summary(rows, os.path.join(a.out, "summary.md"), a.eps, a.k_i)


def pct(x, d=2):
    return "–" if x is None else f"{100 * x:.{d}f} %"


def write_summary(rows: dict, path: str, eps: float, k_i: float):
    L = [f"Offline acceptance, ε = {eps:g} m⁻², k_I = {k_i:g} (acceptance.py).", ""]
    L += ["| scenario | fell | strides | max \\|pitch\\| | wall ms / sim s (MuJoCo, controller) |",
          "|---|---|---|---|---|"]
    for n, r in rows.items():
        mp = max((s["pitch_max_deg"] for s in r["strides"]), default=float("nan"))
        fall = f"yes, {r['fall_time']:.1f} s ({r['fall_reason']})" if r["fell"] else "no"
        L.append(f"| {n} | {fall} | {len(r['strides'])} | {mp:.1f}° | "
                 f"{r['ms_wall_per_sim_second']:.0f} ({r['ms_wall_per_sim_second_mujoco']:.0f}, "
                 f"{r['ms_wall_per_sim_second_controller']:.0f}) |")
    L += ["", "Speed segments (apex speed vs command):", "",
          "| scenario | v_c [m/s] | strides | within 2 % after (strides) | RMS err last 10 | "
          "mean last 10 [m/s] |", "|---|---|---|---|---|---|"]
    for n, r in rows.items():
        if not (n.startswith("commands") or n.startswith("marathon")):
            continue
        for sg in r["summary"]["segments"]:
            L.append(f"| {n} | {sg['commanded']} | {sg['strides']} | {sg['settle_strides']} | "
                     f"{pct(sg['rms_last10'])} | {sg['mean_speed_last10']:.3f} |")
    L += ["", "Robot vs resynced template, per stride (first stride left out):", "",
          "| scenario | contact time: max diff (share ≤ 10 %) | period | peak leg force | "
          "CoM height RMS: max (mean) |", "|---|---|---|---|---|"]
    for n, r in rows.items():
        tc = r["summary"]["template"]

        def cell(k):
            v = tc[k]
            return "–" if v["max_rel"] is None else \
                f"{pct(v['max_rel'], 1)} ({pct(v['within_10pct'], 0)})"
        z = tc["com_height_rms"]
        zc = "–" if z["max"] is None else f"{100 * z['max']:.2f} cm ({100 * z['mean']:.2f} cm)"
        L.append(f"| {n} | {cell('contact_time')} | {cell('period')} | "
                 f"{cell('peak_leg_force')} | {zc} |")
    L += ["", "Recoveries (strides from the disturbed stride until the apex speed stays within "
          "2 % of the command):", "", "| scenario | strides to 2 % | largest deviation |",
          "|---|---|---|"]
    for n, r in rows.items():
        rc = r["summary"]["recovery"]
        if rc:
            L.append(f"| {n} | {rc.get('strides_to_2pct')} | {pct(rc.get('max_dev'), 1)} |")
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")
    print("\n".join(L))


if __name__ == "__main__":
    main()
