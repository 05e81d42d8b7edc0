"""The report of a 3-D anchoring run through ROS 2 (``run_anchor.py --robot monopod3d``).

``anchor_node3d.py`` records the robot's strides (measured apex to measured apex) and what the
node published; this module turns them into the report's ``summary`` with the offline trial's
metrics (``offline_trial3d.summarise``, ``push_recovery``, ``circle_metrics``: one definition of
a circle's yaw rate and radius for both phases), adds what only a whole run shows (the
figure-8's closure, the straight run's drift), and draws the figure: a top view (robot,
template, commanded path) and the heading against time.

The circles: windows of one full turn (2π/|ψ̇|) from the command's time (``circles``) and
from the command's time shifted by half the node's yaw-rate ramp (``circles_of_shaped_command``:
a linear ramp over τ turns the heading as a step at τ/2 would; the node ramps at
``anchor_node3d.YAW_ACCEL``), with the radius fitted after the ramp and the robot's heading
change compared with the ramped command's over the same window (``yaw_rate_error``: a window
that holds half a ramp is turned less by the command itself). The acceptance bounds are read
on the second.
"""
from __future__ import annotations

import math

import numpy as np

from anchor_node3d import TEMPLATE3_COLS, YAW_ACCEL
from offline_trial3d import circle_metrics, push_recovery, summarise


def _res_for_metrics(raw: dict, cmds, pushes) -> dict:
    """The raw result in the shape the offline metrics read."""
    return dict(strides=raw["strides"], fell=raw["fell"], fall_reason=raw["fall_reason"],
                fall_time=raw["fall_time"], sim_seconds=raw["sim_seconds"],
                wall_seconds=raw["wall_seconds"],
                config=dict(cmd_vel=[tuple(c) for c in cmds], yaw_accel=YAW_ACCEL,
                            pushes=[tuple(p) for p in pushes]))


def _steady_circles(out: dict, strides, cmds) -> None:
    """Each turning segment's circles of the ramped command with the radius fitted on the
    steady part only (after the node's ramp to the segment's yaw rate has ended)."""
    for seg in out.get("segments", []):
        if seg["commanded_yaw_rate"] == 0.0:
            continue
        a, wz = seg["t_start"], seg["commanded_yaw_rate"]
        later = [c for c in cmds if c[0] > a + 1e-9]
        b = later[0][0] if later else math.inf
        prev = [c[3] for c in cmds if c[0] < a - 1e-9]
        ramp = abs(wz - (prev[-1] if prev else 0.0)) / YAW_ACCEL
        # The ramped command keeps this rate until the midpoint of the next command's ramp.
        ramp_next = abs(later[0][3] - wz) / YAW_ACCEL if later else 0.0
        circles = circle_metrics(strides, a, b + ramp_next / 2 + 1e-6, ramp / 2, b,
                                 fit_from=a + ramp)
        # The commanded heading change over the same window: the window holds part of the
        # node's ramps, where the command itself turns slower than ψ̇ (a whole ramp turns as a
        # step at its midpoint, half of one does not).
        t = np.array([s["t_apex"] for s in strides])
        ref = np.array([s["heading_ref"] for s in strides])
        for c in circles:
            d_ref = float(np.interp(c["t_end"], t, ref) - np.interp(c["t_start"], t, ref))
            c["commanded_heading_change"] = d_ref
            c["commanded_mean_yaw_rate"] = d_ref / (c["t_end"] - c["t_start"])
            c["yaw_rate_error"] = c["heading_change"] / d_ref - 1.0 if d_ref else None
        seg["circles_of_shaped_command"] = circles


def ramped_heading(cmds, times, psi0: float, dt: float = 0.001) -> list[float]:
    """The commanded heading at ``times`` (sorted): ψ0 plus the integral of the commands' yaw
    rates ramped at YAW_ACCEL, as the node's reference (and anchor_node3d's) advances."""
    out, t, psi, rate, i = [], 0.0, psi0, 0.0, 0
    for tq in times:
        while t < tq - 1e-12:
            while i + 1 < len(cmds) and cmds[i + 1][0] <= t + 1e-12:
                i += 1
            target = cmds[i][3] if cmds and cmds[i][0] <= t + 1e-12 else 0.0
            rate = min(max(target, rate - YAW_ACCEL * dt), rate + YAW_ACCEL * dt)
            psi += rate * dt
            t += dt
        out.append(psi)
    return out


def _as_followed(raw: dict, cmds) -> tuple[list, list]:
    """Strides and commands with each yaw rate replaced by what the node followed (its clip to
    the steering limit, gait_state.yaw_rate at the apex), and the commanded heading ramped to
    it: the circles of a clipped command."""
    strides = [dict(s, commanded_yaw_rate=s["template"]["yaw_rate"]) for s in raw["strides"]]
    out = []
    for c in cmds:
        seg = [s for s in strides if s["t_apex"] >= c[0]]
        wz = seg[min(len(seg) - 1, 5)]["commanded_yaw_rate"] if seg else c[3]
        out.append((c[0], c[1], c[2], wz))
    for s in strides:   # one value per segment (the followed rate, constant in the segment)
        k = max(i for i, c in enumerate(out) if c[0] <= s["t_apex"] + 1e-9)
        s["commanded_yaw_rate"] = out[k][3]
    refs = ramped_heading(out, [s["t_apex"] for s in strides], raw["initial"]["heading"])
    for s, r in zip(strides, refs):
        s["heading_ref"] = r
    return strides, out


def summary3d(raw: dict, cmds, pushes) -> dict:
    """Acceptance figures of a run: ``summarise`` (per command segment: speed settling,
    circles, heading error), pushes, and the whole-run ones. Where the node clipped a yaw rate
    to its limit, ``as_followed`` has the circles of the yaw rate it followed."""
    res = _res_for_metrics(raw, cmds, pushes)
    out = summarise("ros", res)
    st = raw["strides"]
    _steady_circles(out, st, cmds)
    if st and any(0.0 < abs(s["template"]["yaw_rate"]) < abs(s["commanded_yaw_rate"]) - 1e-6
                  for s in st[-5:]):
        fst, fcmds = _as_followed(raw, cmds)
        fol = summarise("ros", dict(res, strides=fst, config=dict(res["config"], cmd_vel=fcmds)))
        _steady_circles(fol, fst, fcmds)
        out["as_followed"] = fol["segments"]
    if pushes:
        out["pushes"] = push_recovery(res)
    if not st:
        return out
    psi0 = raw["initial"]["heading"]
    x0, y0 = raw["initial"]["x"], raw["initial"]["y"]
    # Straight-line figures against the release line (a run with no turn and no side-slip).
    c, s = math.cos(psi0), math.sin(psi0)
    straight = [r for r in st if r["commanded_yaw_rate"] == 0.0]
    if len(straight) == len(st) and all(cm[2] == 0.0 for cm in cmds):
        out["max_abs_heading_deviation_deg"] = math.degrees(
            max(abs(r["heading"] - psi0) for r in straight))
        out["lateral_drift_m"] = -(st[-1]["x"] - x0) * s + (st[-1]["y"] - y0) * c
    # A figure-8 (or any run that turns and then runs straight again): distance between the
    # apex where the first turn was commanded and the apex where the turns ended.
    turns = [cm for cm in cmds if cm[3] != 0.0]
    if turns:
        t_first = turns[0][0]
        after = [cm for cm in cmds if cm[0] > turns[-1][0] and cm[3] == 0.0]
        if after:
            a = next((r for r in reversed(st) if r["t_apex"] <= t_first), st[0])
            b = next((r for r in st if r["t_apex"] >= after[0][0]), None)
            if b is not None:
                out["turns_closure_m"] = math.hypot(b["x"] - a["x"], b["y"] - a["y"])
                # Where the path comes back: its closest approach to the start point after
                # the last turn was commanded (between apexes, the path is a straight chord:
                # good to a few cm at 1.4 m a stride). A robot that lags the command in time
                # (the node's φ steps at most 0.1 rad a stride) closes its path later.
                pts = [(r["x"], r["y"]) for r in st if r["t_apex"] >= turns[-1][0]]
                best = math.inf
                for (x1, y1), (x2, y2) in zip(pts, pts[1:]):
                    dx, dy = x2 - x1, y2 - y1
                    L2 = dx * dx + dy * dy
                    u = 0.0 if L2 == 0.0 else min(max(((a["x"] - x1) * dx + (a["y"] - y1) * dy)
                                                      / L2, 0.0), 1.0)
                    best = min(best, math.hypot(x1 + u * dx - a["x"], y1 + u * dy - a["y"]))
                out["path_closure_m"] = best if pts[1:] else None
    return out


def resummarise(report: dict) -> dict:
    """``summary3d`` again from a written report (its strides and scenario)."""
    sc = report["parameters"]["scenario"]
    raw = dict(strides=report["strides"], fell=report["fell"],
               fall_reason=report["fall_reason"], fall_time=report["fall_time"],
               sim_seconds=report["sim_seconds"], wall_seconds=report["wall_seconds"],
               initial=report["parameters"]["template"])
    return summary3d(raw, [tuple(c) for c in sc["cmd_vel"]], [tuple(p) for p in sc["pushes"]])


def build_report3d(raw: dict, parameters: dict, node_info: dict) -> dict:
    """The report: fixed keys first (as the planar report), then the rest."""
    cmds = [tuple(c) for c in raw["commands"]]
    pushes = [tuple(p) for p in raw["pushes"]]
    last_diag = raw["diagnostics"][-1] if raw["diagnostics"] else {}
    return dict(
        robot="monopod3d",
        fell=raw["fell"], fall_time=raw["fall_time"], fall_reason=raw["fall_reason"],
        realtime_factor=raw["realtime_factor"],
        strides=raw["strides"], error=raw["error"],
        sim_seconds=raw["sim_seconds"], wall_seconds=raw["wall_seconds"],
        realtime_factor_target=raw["realtime_factor_target"],
        behind_max_s=raw["behind_max_s"], lockstep=raw["lockstep"],
        parameters=dict(parameters, template=raw["initial"],
                        scenario=dict(sim_seconds=raw["sim_seconds"], cmd_vel=cmds,
                                      pushes=pushes, bad_twists=raw["bad_twists"]["windows"])),
        summary=summary3d(raw, cmds, pushes),
        node_diagnostics=last_diag, node=node_info,
        outputs=dict(received=raw["received"], non_finite=raw["non_finite"],
                     rosout_warnings=raw["rosout_warnings"]),
        bad_twists=raw["bad_twists"],
        diagnostics_history=[{k: d.get(k) for k in (
            "_sim", "feedback_live", "measured_apexes", "rejected_commands", "clipped_commands",
            "commanded_yaw_rate", "heading", "steered_strides", "steering_clipped", "faults",
            "overruns")} for d in raw["diagnostics"]],
        force_ref_mismatch_s=raw["force_ref_mismatch_s"])


def print_summary3d(rep: dict):
    s = rep["summary"]
    p = rep["parameters"]
    print(f"run_anchor monopod3d: {p['control']}/{p['feedback']}: fell={rep['fell']} "
          f"({rep['fall_reason']}) strides={s['strides']} sim={rep['sim_seconds']:.1f} s "
          f"wall={rep['wall_seconds']:.1f} s; max |roll| {s.get('max_roll_deg', 0):.1f} deg, "
          f"|pitch| {s.get('max_pitch_deg', 0):.1f} deg")
    for sg in s.get("segments", []):
        line = (f"  t>={sg['t_start']:.1f}s v_c={sg['commanded_speed']:.2f} "
                f"wz={sg['commanded_yaw_rate']:+.2f}: {sg['strides']} strides, speed within 2 %"
                f" after {sg['settle_strides']}")
        for c in sg.get("circles_of_shaped_command", []):
            line += (f"; circle {c['yaw_rate']:+.4f} rad/s R {c['radius']:.2f} m "
                     f"v {c['mean_speed']:.3f}")
        print(line)
    for k in ("max_abs_heading_deviation_deg", "lateral_drift_m", "turns_closure_m",
              "path_closure_m"):
        if k in s:
            print(f"  {k}: {s[k]:.4f}")
    for pu in s.get("pushes", []):
        print(f"  push {pu['impulse']} at {pu['t']:.1f} s: heading error max "
              f"{pu['max_heading_error_deg']:.2f} deg, within 5 deg after "
              f"{pu['strides_until_within_5deg']} strides")
    o = rep["outputs"]
    d = rep["node_diagnostics"]
    print(f"  node outputs non-finite: {o['non_finite']}; bad twists sent "
          f"{rep['bad_twists']['sent']}; node rejected_commands={d.get('rejected_commands')} "
          f"clipped_commands={d.get('clipped_commands')}")


def figure3d(path: str, rep: dict, ttrace) -> None:
    """Top view (robot apexes, the template's CoM path from gait_state, the commanded path) and
    heading against time (robot, template, commanded), apex speed on a second axis."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    st = rep["strides"]
    init = rep["parameters"]["template"]
    tt = {c: ttrace[:, i] for i, c in enumerate(TEMPLATE3_COLS)} if len(ttrace) else None
    fig, ax = plt.subplots(1, 2, figsize=(12, 5.2))
    ax[0].plot([init["x"]] + [s["x"] for s in st], [init["y"]] + [s["y"] for s in st], ".-",
               ms=2, lw=0.8, label="robot (measured apexes)")
    if tt is not None:
        ax[0].plot(tt["x"][::20], tt["y"][::20], "-", lw=0.6, color="tab:orange",
                   label="template (gait_state)")
    t_prev, x, y, pts = 0.0, init["x"], init["y"], [(init["x"], init["y"])]
    for s in st:
        h = s["t_apex"] - t_prev
        x += s["commanded_speed"] * math.cos(s["heading_ref"]) * h
        y += s["commanded_speed"] * math.sin(s["heading_ref"]) * h
        t_prev = s["t_apex"]
        pts.append((x, y))
    pts = np.array(pts)
    ax[0].plot(pts[:, 0], pts[:, 1], "k:", lw=1, label="commanded (heading × speed)")
    ax[0].set_aspect("equal")
    ax[0].set_xlabel("x [m]")
    ax[0].set_ylabel("y [m]")
    ax[0].legend(fontsize=8)
    p = rep["parameters"]
    ax[0].set_title(f"top view: {p['control']}, feedback {p['feedback']}"
                    f" ({'fell' if rep['fell'] else 'no fall'})")
    t = [s["t_apex"] for s in st]
    ax[1].plot(t, [s["heading"] for s in st], ".-", ms=2, label="robot heading (apex)")
    if tt is not None:
        # The template's velocity direction (its base heading + side-slip), unwrapped.
        ax[1].plot(tt["t"][::10], np.unwrap(np.arctan2(tt["vy"][::10], tt["vx"][::10])), "-",
                   lw=0.6, color="tab:orange", label="template velocity direction")
    ax[1].plot(t, [s["heading_ref"] for s in st], "k:", label="commanded heading")
    ax[1].set_xlabel("sim time [s]")
    ax[1].set_ylabel("heading [rad]")
    ax2 = ax[1].twinx()
    ax2.plot(t, [s["apex_speed"] for s in st], "g.", ms=2)
    ax2.set_ylabel("robot apex speed [m/s]", color="g")
    ax[1].legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
