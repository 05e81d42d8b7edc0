"""The report of an anchoring run through ROS 2: robot strides against the template's (no ROS here).

``anchor_node.py`` measures the robot (its strides, a 1 kHz trace) and records what the node
published (every ``gait_state`` as a 1 kHz template trace, every ``gait_events`` event);
``run_anchor.py`` turns that into the report with the functions below. Kept free of ROS and
MuJoCo so that the unit tests (``test_anchor.py``) run in any Python with numpy.

Template strides are rebuilt from the node's events, in the node's terms:

* a **stance** is a TOUCHDOWN and the LIFTOFF that follows it (contact time = the difference of
  their stamps; peak leg force = the largest leg-force magnitude among the ``gait_state``
  samples in between, F = k·s + d·ṡ as the message documents);
* its **apex** is the template's next APEX event, or, when a RESYNC restarts the template before
  it gets there, the ballistic apex of its LIFTOFF state (t_lo + ż/g, speed ẋ, height
  z + ż²/2g): in flight the template's state is exactly ballistic;
* its **start** is the latest APEX or RESYNC before the touchdown (the node's stride runs from
  an apex, measured or its own, to the next apex), so period = apex − start.

A robot stride (measured apex to measured apex, with its own touchdown) is paired with the
template stance whose touchdown is nearest to the robot's (within ``MATCH_WINDOW``): with
``feedback: resync`` that is the stride the template made from the robot's last apex; with
``speed``/``none`` the template runs its own phase and the pairing is by time.

SI units: s, m, m/s, N.
"""
from __future__ import annotations

import bisect
import math

import numpy as np

# GaitEvent kinds (msg/GaitEvent.msg).
TOUCHDOWN, LIFTOFF, APEX, FALL, RESYNC = 0, 1, 2, 3, 4
KIND_NAMES = {TOUCHDOWN: "TOUCHDOWN", LIFTOFF: "LIFTOFF", APEX: "APEX", FALL: "FALL",
              RESYNC: "RESYNC"}

# Columns of the traces anchor_node.py records (one row per millisecond of sim time).
ROBOT_COLS = ("t", "x", "z", "floor_est", "floor_true", "vx", "vz", "pitch", "leg_angle",
              "leg_s", "leg_force", "hip_torque", "stance", "leg_target")
TEMPLATE_COLS = ("t", "x", "z", "vx", "vz", "stance", "force", "compression", "amplitude",
                 "commanded_speed", "stride")
# Columns of an event row.
EVENT_COLS = ("t", "kind", "stride", "x", "z", "vx", "vz", "dx", "dz", "dvx", "dvz")

# Largest distance between a robot touchdown and the template touchdown it is paired with [s]
# (a third of the shortest stride period of the gaits run here, 0.29 s).
MATCH_WINDOW = 0.1


def as_table(rows, cols) -> dict[str, np.ndarray]:
    """A flat row-major float sequence (or a 2-D array) as a dict of named columns."""
    a = np.asarray(rows, dtype=float).reshape(-1, len(cols))
    return {c: a[:, i] for i, c in enumerate(cols)}


def template_stances(events: list[tuple], ttrace: dict[str, np.ndarray],
                     gravity: float = 9.81) -> list[dict]:
    """The template's stances with their contact time, peak force, start, apex and period.

    ``events``: rows of ``EVENT_COLS`` (any order); ``ttrace``: the template trace (columns of
    ``TEMPLATE_COLS``). See the module docstring for the definitions."""
    ev = sorted(events, key=lambda e: e[0])
    starts = [e for e in ev if e[1] in (APEX, RESYNC)]
    start_t = [e[0] for e in starts]
    t_tr = ttrace["t"] if ttrace else np.zeros(0)
    out = []
    pending_td = None
    for i, e in enumerate(ev):
        if e[1] == TOUCHDOWN:
            pending_td = e
        elif e[1] == LIFTOFF and pending_td is not None:
            td, lo = pending_td, e
            pending_td = None
            t_td, t_lo = td[0], lo[0]
            peak = None
            if len(t_tr):
                a, b = np.searchsorted(t_tr, [t_td - 1e-9, t_lo + 1e-9])
                if b > a:
                    peak = float(np.max(ttrace["force"][a:b]))
            # Start: the latest apex or resync before the touchdown.
            k = bisect.bisect_right(start_t, t_td) - 1
            t_start = starts[k][0] if k >= 0 else None
            # Apex: the next APEX after the liftoff, unless a touchdown or a resync comes first.
            apex = None
            for f in ev[i + 1:]:
                if f[1] == APEX:
                    apex = dict(t=f[0], speed=f[5], height=f[4], source="event")
                    break
                if f[1] in (TOUCHDOWN, RESYNC, FALL):
                    break
            if apex is None:
                vz = lo[6]
                t_up = max(vz, 0.0) / gravity
                apex = dict(t=t_lo + t_up, speed=lo[5], height=lo[4] + vz * t_up
                            - 0.5 * gravity * t_up * t_up, source="liftoff")
            out.append(dict(t_touchdown=t_td, t_liftoff=t_lo, contact_time=t_lo - t_td,
                            peak_leg_force=peak, t_start=t_start, t_apex=apex["t"],
                            apex_speed=apex["speed"], apex_height=apex["height"],
                            apex_source=apex["source"],
                            period=(apex["t"] - t_start) if t_start is not None else None,
                            stride=int(td[2])))
    return out


def attach_template(strides: list[dict], stances: list[dict],
                    window: float = MATCH_WINDOW) -> None:
    """Adds ``template`` (apex_speed, period, contact_time, peak_leg_force, …) to each robot
    stride: the template stance whose touchdown is nearest the robot's touchdown."""
    tds = [s["t_touchdown"] for s in stances]
    for r in strides:
        tm = dict(apex_speed=None, period=None, contact_time=None, peak_leg_force=None)
        t_r = r.get("t_touchdown")
        if t_r is not None and tds:
            k = bisect.bisect_left(tds, t_r)
            best = min((j for j in (k - 1, k) if 0 <= j < len(tds)),
                       key=lambda j: abs(tds[j] - t_r))
            if abs(tds[best] - t_r) <= window:
                s = stances[best]
                tm.update(apex_speed=s["apex_speed"], period=s["period"],
                          contact_time=s["contact_time"], peak_leg_force=s["peak_leg_force"],
                          apex_height=s["apex_height"], t_touchdown=s["t_touchdown"],
                          t_apex=s["t_apex"], apex_source=s["apex_source"])
        r["template"] = tm


def attach_com_height_rms(strides: list[dict], rtrace: dict, ttrace: dict) -> None:
    """CoM height difference robot − template over each robot stride, RMS [m], on the samples
    both have (same millisecond stamps). Robot: CoM height above its floor estimate (what it
    sends on measured_odom); template: its CoM height (floor at 0)."""
    if not rtrace or not ttrace or not len(rtrace["t"]) or not len(ttrace["t"]):
        return
    rk = np.rint(rtrace["t"] * 1000.0).astype(np.int64)
    tk = np.rint(ttrace["t"] * 1000.0).astype(np.int64)
    common, ri, ti = np.intersect1d(rk, tk, assume_unique=False, return_indices=True)
    dz = (rtrace["z"][ri] - rtrace["floor_est"][ri]) - ttrace["z"][ti]
    tc = common / 1000.0
    for r in strides:
        a, b = np.searchsorted(tc, [r["t_apex"] - r["period"], r["t_apex"]])
        if b > a:
            r["template"]["com_height_rms"] = float(np.sqrt(np.mean(dz[a:b] ** 2)))
        else:
            r["template"]["com_height_rms"] = None


def segment_metrics(strides: list[dict], cmds: list[tuple[float, float]], band: float = 0.02,
                    within: int = 25) -> list[dict]:
    """Per command segment: strides until the apex speed is (and stays) within ``band`` of the
    command (``settle_strides``, 1 = the first stride of the segment), whether that is within
    ``within`` strides, RMS relative error and mean over the last 10 strides."""
    bounds = sorted(t for t, _ in cmds if t > 0.0)
    starts = [0.0] + bounds
    ends = bounds + [math.inf]
    segs = []
    for t0, t1 in zip(starts, ends):
        seg = [s for s in strides if t0 <= s["t_apex"] < t1]
        if not seg:
            continue
        vc = seg[-1]["commanded_speed"]
        err = [(s["apex_speed"] - vc) / vc for s in seg]
        settle = None
        for i in range(len(err)):
            if all(abs(e) <= band for e in err[i:]):
                settle = i + 1
                break
        last = err[-10:]
        segs.append(dict(t_start=t0, commanded=vc, strides=len(seg), settle_strides=settle,
                         settled_within=(settle is not None and settle <= within),
                         rms_last10=math.sqrt(sum(e * e for e in last) / len(last)),
                         mean_speed_last10=sum(s["apex_speed"] for s in seg[-10:]) / len(last),
                         max_abs_err_last10=max(abs(e) for e in last),
                         max_pitch_deg=max(s["pitch_max_deg"] for s in seg)))
    return segs


def template_comparison(strides: list[dict], skip: int = 1) -> dict:
    """Robot vs template per stride: relative differences of contact time, period and peak leg
    force (worst, mean, share ≤ 10 %), CoM height RMS difference (worst, mean, share ≤ 2 cm).
    The first ``skip`` strides (the release) are left out; strides the template has no pair
    for are counted as ``missing``."""
    rows = strides[skip:]
    out = {}
    for key in ("contact_time", "period", "peak_leg_force"):
        d = [abs(r[key] - r["template"][key]) / abs(r["template"][key]) for r in rows
             if r.get(key) and r["template"].get(key)]
        out[key] = dict(max_rel=max(d) if d else None, mean_rel=sum(d) / len(d) if d else None,
                        within_10pct=(sum(1 for x in d if x <= 0.10) / len(rows)) if rows else None,
                        missing=len(rows) - len(d))
    z = [r["template"].get("com_height_rms") for r in rows]
    z = [x for x in z if x is not None]
    out["com_height_rms"] = dict(max=max(z) if z else None, mean=sum(z) / len(z) if z else None,
                                 within_2cm=(sum(1 for x in z if x <= 0.02) / len(rows))
                                 if rows else None)
    return out


def recovery(strides: list[dict], t_event: float | None = None, x_event: float | None = None,
             band: float = 0.02) -> dict | None:
    """Strides from the disturbed stride (the first apex at or after ``t_event``, or at or past
    ``x_event``) until the apex speed stays within ``band`` of the command to the end, and the
    largest relative deviation after it."""
    if t_event is None and x_event is None:
        return None
    if x_event is not None:
        i0 = next((i for i, r in enumerate(strides) if r["x_apex"] >= x_event), None)
    else:
        i0 = next((i for i, r in enumerate(strides) if r["t_apex"] >= t_event), None)
    if i0 is None:
        return dict(event_stride=None, strides_to_2pct=None, max_dev=None, t_event=None)
    err = [abs(r["apex_speed"] - r["commanded_speed"]) / r["commanded_speed"]
           for r in strides[i0:]]
    back = None
    for k in range(len(err)):
        if all(e <= band for e in err[k:]):
            back = k
            break
    return dict(event_stride=i0, strides_to_2pct=back, max_dev=max(err),
                t_event=strides[i0]["t_apex"])


def non_finite_fields(values) -> int:
    """How many of ``values`` (floats) are NaN or infinite."""
    return sum(1 for v in values if not math.isfinite(v))


def figure(path: str, report: dict, rtrace: dict, ttrace: dict, window: float = 1.2) -> None:
    """Robot against template: apex speed per stride with the commands; CoM height, leg force
    and pitch over ``window`` seconds near the end of the run (the settled gait)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    st = report["strides"]
    fig, ax = plt.subplots(4, 1, figsize=(10, 12))
    n = np.arange(1, len(st) + 1)
    ax[0].plot(n, [s["apex_speed"] for s in st], ".-", ms=3, label="robot (measured apex)")
    ax[0].plot(n, [s["template"]["apex_speed"] if s["template"]["apex_speed"] is not None
                   else np.nan for s in st], "x", ms=3, label="template (its apex)")
    ax[0].step(n, [s["commanded_speed"] for s in st], "k:", where="mid", label="cmd_vel")
    ax[0].set_xlabel("stride")
    ax[0].set_ylabel("apex speed [m/s]")
    cfg = report.get("parameters", {})
    ax[0].set_title(f"{cfg.get('control', '?')} control, feedback: {cfg.get('feedback', '?')}"
                    f" — through ROS 2 ({'fell' if report['fell'] else 'no fall'})")
    ax[0].legend()
    ax[0].grid(True)
    if rtrace and len(rtrace["t"]):
        t1 = rtrace["t"][-1]
        t0 = max(rtrace["t"][0], t1 - window)
        r = (rtrace["t"] >= t0) & (rtrace["t"] <= t1)
        m = (ttrace["t"] >= t0) & (ttrace["t"] <= t1) if ttrace else None
        ax[1].plot(rtrace["t"][r], rtrace["z"][r] - rtrace["floor_est"][r],
                   label="robot CoM height above its floor estimate")
        if m is not None:
            ax[1].plot(ttrace["t"][m], ttrace["z"][m], "--", label="template CoM height")
        ax[1].set_ylabel("height [m]")
        ax[1].legend()
        ax[1].grid(True)
        ax[2].plot(rtrace["t"][r], np.where(rtrace["stance"][r] > 0.5, rtrace["leg_force"][r],
                                            np.nan), label="robot leg force (stance)")
        if m is not None:
            ax[2].plot(ttrace["t"][m], ttrace["force"][m], "--",
                       label="template leg force (gait_state)")
        ax[2].set_ylabel("force [N]")
        ax[2].legend()
        ax[2].grid(True)
        ax[3].plot(rtrace["t"][r], np.degrees(rtrace["pitch"][r]), label="torso pitch")
        ax[3].plot(rtrace["t"][r], np.degrees(rtrace["leg_angle"][r]), label="leg world angle")
        ax[3].plot(rtrace["t"][r], np.degrees(rtrace["leg_target"][r]), ":",
                   label="leg target (VBLA, retraction)")
        ax[3].set_ylabel("angle [deg]")
        ax[3].set_xlabel("sim time [s]")
        ax[3].legend()
        ax[3].grid(True)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
