#!/usr/bin/env python3
"""One command: the quartic_gait_node and the MuJoCo monopod anchored to it, through ROS 2.

Starts the project's node (the release binary) with simulated time, runs ``anchor_node.py``
against it for a scenario, and writes the report (JSON) and optionally a figure and an MCAP bag
of every topic::

    run_anchor.py [--robot monopod|monopod3d] --sim-seconds S [--control impedance|force]
                  [--feedback none|speed|resync]
                  [--cmd-vel T:VX[:VY[:WZ]] ...] [--push T:IX[:IY] ...] [--step X:H ...]
                  [--inject-bad-odom T:DURATION[:KIND] ...] [--realtime-factor R]
                  [--bad-twist T:KIND[:DURATION] ...] [--start-speed V]
                  --report OUT.json [--bag DIR] [--figure OUT.png] [--animation OUT.gif]
                  [--node-bin PATH] [--node-param NAME:=VALUE ...] [--domain-id N]

``--robot monopod`` (the default) is the planar monopod (``anchor_node.py``); ``monopod3d`` the
free 3-D monopod that turns (``anchor_node3d.py``): its ``--cmd-vel`` takes the whole Twist
(VX, VY in the template's base frame, WZ its yaw rate; ``T:V`` is ``T:V:0:0``), its ``--push``
a world-frame impulse (IX, IY), ``--bad-twist`` sends NaN / infinite / out-of-limit Twists, and
each stride of its report adds ``x``, ``y``, ``heading``, ``commanded_yaw_rate`` and
``roll_max_deg``; ``--figure`` is then a top view and the heading against time, and
``--animation`` renders the robot (MuJoCo's offscreen renderer, else a stick figure).

Everything runs in a private network namespace with only loopback (the script re-executes
itself under ``tests/netns_run.sh``; without namespaces, that script falls back to
``ROS_LOCALHOST_ONLY=1``), on ROS domain ``--domain-id`` (default 79): no DDS packet leaves the
machine, and two runs on one machine do not see each other.

The ROS 2 Python environment: run it with the venv's Python that has rclpy, mujoco and numpy
(``.venv-ros``); our message types come from the colcon build ``--ros-build`` (default
``$QG_ROS_BUILD``, else ``.venv-ros-build`` at the repository root), whose paths are put on
``PYTHONPATH`` and ``LD_LIBRARY_PATH`` for the re-executed process.

Node parameters (defaults, overridable with ``--node-param``): ``use_sim_time:=true``,
``energy_regulation:=30.0`` (NOTES.md: the robot's losses need that authority),
``amplitude:=0.12149`` (δ_ff of 5.46 m/s at ε = 30: the template starts on the marathon gait
and the robot is released at its apex), ``feedback:=<--feedback>``,
``feedback_integral_gain:=0.05``, ``world_frame:=odom``; in force mode also
``feedback_max_amplitude_step:=0.25``.

Exit status: 0 when the run completed (a fall is a result, in the report), 2 when it could not
run (node missing or silent, discovery failed), 130 when interrupted.
"""
from __future__ import annotations

import argparse
import ctypes
import json
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)

MARKER = "QG_ANCHOR_INNER"
DEFAULT_NODE_PARAMS = {
    "use_sim_time": "true",
    "energy_regulation": "30.0",
    "amplitude": "0.12149",
    "feedback_integral_gain": "0.05",
    "world_frame": "odom",
}

# Force mode adds a slew limit on the regulator's δ: the leg then tracks a template whose
# force stays within what a 3 kN leg gives after a speed step (NOTES.md, "Force mode and the
# 5.8 → 4.6 m/s step"); impedance mode closes the law on its own leg and needs none.
FORCE_NODE_PARAMS = {"feedback_max_amplitude_step": "0.25"}


# Topics the recorder must be on before the run starts (the node's and the anchor's).
BAG_TOPICS = ("/clock", "/measured_odom", "/cmd_vel", "/gait_state", "/gait_events",
              "/leg_force", "/com_odom", "/diagnostics")


def parse_args(argv):
    from anchor_node import add_scenario_args

    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_scenario_args(ap)
    ap.add_argument("--robot", choices=("monopod", "monopod3d"), default="monopod")
    ap.add_argument("--bad-twist", nargs="*", default=[], metavar="T:KIND[:DURATION]",
                    help="monopod3d: Twists with a NaN speed (nan), an infinite yaw rate (inf) "
                         "or a 5 rad/s yaw rate (limit) every 10 ms for DURATION s (0.05)")
    ap.add_argument("--start-speed", type=float, default=None, metavar="V",
                    help="start the template on the limit cycle of V m/s (sets the node's "
                         "amplitude from `quartic_gait speed-regulate`; default 5.46)")
    ap.add_argument("--animation", metavar="OUT.gif",
                    help="monopod3d: a 6 s animation of the robot from the first command")
    ap.add_argument("--feedback", choices=("none", "speed", "resync"), default=None,
                    help="the node's feedback mode (default: speed; resync in force mode)")
    ap.add_argument("--report", required=True, metavar="OUT.json")
    ap.add_argument("--bag", metavar="DIR", help="record every topic into an MCAP rosbag2")
    ap.add_argument("--figure", metavar="OUT.png")
    ap.add_argument("--trace", metavar="OUT.npz", help="save the 1 kHz robot/template traces")
    ap.add_argument("--node-bin", default=os.path.join(ROOT, "target/release/quartic_gait_node"))
    ap.add_argument("--node-param", nargs="*", default=[], metavar="NAME:=VALUE")
    ap.add_argument("--domain-id", type=int, default=79)
    ap.add_argument("--ros-build", default=os.environ.get(
        "QG_ROS_BUILD", os.path.join(ROOT, ".venv-ros-build")),
        help="colcon build of our messages (install/quartic_gait)")
    ap.add_argument("--no-netns", action="store_true",
                    help="do not enter a private network namespace (DDS on this host's "
                         "loopback only, ROS_LOCALHOST_ONLY=1)")
    ap.add_argument("--quiet", action="store_true")
    return ap.parse_args(argv)


def reexec(a, argv):
    """Re-executes this script with our message types on the paths, in a private netns."""
    env = dict(os.environ)
    env[MARKER] = "1"
    # Every package of the build (quartic_gait; tf2_msgs where .ci/ros_venv.sh built its
    # stand-in, so that a bag can record /tf too).
    install = os.path.join(os.path.abspath(a.ros_build), "install")
    pkgs = sorted(d for d in os.listdir(install) if os.path.isdir(os.path.join(install, d))) \
        if os.path.isdir(install) else []
    sites = [os.path.join(install, d, "lib", "python3.11", "site-packages") for d in pkgs]
    libs = [os.path.join(install, d, "lib") for d in pkgs]
    env["PYTHONPATH"] = os.pathsep.join([*sites, *filter(None, [env.get("PYTHONPATH")])])
    env["LD_LIBRARY_PATH"] = os.pathsep.join([*libs, *filter(None, [env.get("LD_LIBRARY_PATH")])])
    env["ROS_DOMAIN_ID"] = str(a.domain_id)
    if getattr(a, "animation", None):
        # MuJoCo picks its OpenGL backend at import: headless EGL for the offscreen renderer.
        env.setdefault("MUJOCO_GL", "egl")
    env.pop("RMW_IMPLEMENTATION", None)  # rclpy's default (Fast DDS): the one the wheels ship
    cmd = [sys.executable, os.path.abspath(__file__), *argv]
    if a.no_netns:
        env["ROS_LOCALHOST_ONLY"] = "1"
    else:
        cmd = [os.path.join(ROOT, "tests", "netns_run.sh"), *cmd]
    os.execve(cmd[0], cmd, env)


def _die_with_parent():
    """Child processes get SIGKILL if this process dies without cleaning up (Linux)."""
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except OSError:
        pass


def process_cpu_seconds(pid: int) -> float | None:
    """User + system CPU time of a process, all its threads [s] (Linux /proc)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return None


def stop_process(p: subprocess.Popen, grace: float = 5.0) -> int | None:
    """SIGINT, then SIGKILL after ``grace`` seconds; returns the exit status."""
    if p.poll() is None:
        p.send_signal(signal.SIGINT)
        try:
            p.wait(grace)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(5)
    return p.returncode


def node_command(a, feedback: str) -> tuple[list[str], dict]:
    """The node's command line and its parameters (``--node-param`` overrides the defaults)."""
    params = dict(DEFAULT_NODE_PARAMS, feedback=feedback)
    if a.start_speed is not None:
        params["amplitude"] = f"{start_amplitude(a, params):.8f}"
    if a.control == "force":
        params.update(FORCE_NODE_PARAMS)
    for item in a.node_param:
        k, _, v = item.partition(":=")
        if not v:
            raise SystemExit(f"--node-param {item!r}: expected NAME:=VALUE")
        params[k] = v
    cmd = [a.node_bin, "--ros-args"]
    for k, v in params.items():
        cmd += ["-p", f"{k}:={v}"]
    return cmd, params


def start_amplitude(a, params: dict) -> float:
    """δ of the template's limit cycle at ``--start-speed`` with the run's parameters, from the
    project's CLI beside the node binary (``quartic_gait speed-regulate``)."""
    cli = os.path.join(os.path.dirname(a.node_bin), "quartic_gait")
    cmd = [cli, "speed-regulate", "--target-speed", str(a.start_speed), "--json"]
    for k in ("energy_regulation", "vbla_mu", "mass", "stiffness", "leg_length", "gravity"):
        if k in params:
            cmd += ["-p", f"{k}:={params[k]}"]
    for item in a.node_param:
        k, _, v = item.partition(":=")
        if k in ("energy_regulation", "vbla_mu", "mass", "stiffness", "leg_length", "gravity"):
            cmd += ["-p", f"{k}:={v}"]
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, check=True, timeout=60)
    except (OSError, subprocess.SubprocessError) as e:
        raise SystemExit(f"run_anchor: --start-speed needs {cli} (cargo build --release): {e}")
    return float(json.loads(out.stdout)["amplitude"])


def parse_twists(items) -> list[tuple[float, float, float, float]]:
    """``T:VX[:VY[:WZ]]`` → (T, VX, VY, WZ), as the offline trial reads them."""
    from offline_trial3d import parse_cmd
    return parse_cmd(items)


def parse_bad_twists(items) -> list[tuple[float, str, float]]:
    from anchor_node3d import BAD_TWIST_KINDS

    out = []
    for it in items or []:
        parts = it.split(":")
        if len(parts) not in (2, 3) or parts[1] not in BAD_TWIST_KINDS:
            raise SystemExit(f"--bad-twist wants T:KIND[:DURATION], KIND one of "
                             f"{'|'.join(BAD_TWIST_KINDS)}; got {it!r}")
        out.append((float(parts[0]), parts[1], float(parts[2]) if len(parts) > 2 else 0.05))
    return out


def config3d_from_args(a):
    import anchor_node3d
    from offline_trial3d import parse_push as parse_push3

    return anchor_node3d.AnchorConfig3D(
        sim_seconds=a.sim_seconds, control=a.control, cmd_vel=parse_twists(a.cmd_vel),
        pushes=parse_push3(a.push), bad_twists=parse_bad_twists(a.bad_twist),
        realtime_factor=a.realtime_factor, max_lag=a.max_lag, world_frame=a.world_frame,
        domain_id=a.domain_id, qpos_every=0.05 if a.animation else 0.0)


def check_planar_args(a):
    """The planar robot's scenario options in their planar form (a clear error otherwise)."""
    for it in a.cmd_vel:
        if len(it.split(":")) > 2:
            f = parse_twists([it])[0]
            if f[2] != 0.0 or f[3] != 0.0:
                raise SystemExit(f"run_anchor: --cmd-vel {it}: the planar monopod runs straight;"
                                 " use --robot monopod3d for linear.y or angular.z")
    for it in a.push:
        if len(it.split(":")) > 2:
            raise SystemExit(f"run_anchor: --push {it}: the planar monopod takes T:IMPULSE")
    if a.bad_twist or a.animation:
        raise SystemExit("run_anchor: --bad-twist and --animation are for --robot monopod3d")
    a.cmd_vel = [":".join(it.split(":")[:2]) for it in a.cmd_vel]


def build_report(a, feedback: str, node_cmd, raw: dict, node_info: dict) -> dict:
    """The report: fixed keys first (other tools read them), then the rest."""
    import anchor_report as rep

    ttrace = rep.as_table(raw["template_trace"], rep.TEMPLATE_COLS)
    rtrace = rep.as_table(raw["robot_trace"], rep.ROBOT_COLS)
    g = raw["initial"]["parameters"]["gravity"]
    stances = rep.template_stances(raw["events"], ttrace, gravity=g)
    strides = raw["strides"]
    rep.attach_template(strides, stances)
    rep.attach_com_height_rms(strides, rtrace, ttrace)
    cmds = [tuple(c) for c in raw["commands"]]
    summary = dict(
        strides=len(strides),
        max_pitch_deg=max((s["pitch_max_deg"] for s in strides), default=None),
        segments=rep.segment_metrics(strides, cmds),
        template=rep.template_comparison(strides),
    )
    if raw["pushes"]:
        summary["recovery_push"] = rep.recovery(strides, t_event=raw["pushes"][0][0])
    for x, h in raw["steps"]:
        summary.setdefault("recovery_steps", []).append(
            dict(x=x, height=h, **(rep.recovery(strides, x_event=x) or {})))
    kinds = {}
    for e in raw["events"]:
        name = rep.KIND_NAMES.get(e[1], str(e[1]))
        kinds[name] = kinds.get(name, 0) + 1
    last_diag = raw["diagnostics"][-1] if raw["diagnostics"] else {}
    return dict(
        fell=raw["fell"], fall_time=raw["fall_time"], fall_reason=raw["fall_reason"],
        realtime_factor=raw["realtime_factor"],
        strides=strides,
        error=raw["error"],
        sim_seconds=raw["sim_seconds"], wall_seconds=raw["wall_seconds"],
        realtime_factor_target=raw["realtime_factor_target"],
        behind_max_s=raw["behind_max_s"], lockstep=raw["lockstep"],
        parameters=dict(control=a.control, feedback=feedback, node_command=node_cmd,
                        template=raw["initial"], max_lag_s=a.max_lag,
                        scenario=dict(sim_seconds=a.sim_seconds, cmd_vel=raw["commands"],
                                      pushes=raw["pushes"], steps=raw["steps"],
                                      bad_odom=raw["bad_odom"]["windows"])),
        summary=summary,
        template_events=kinds,
        node_diagnostics=last_diag,
        node=node_info,
        outputs=dict(received=raw["received"], non_finite=raw["non_finite"],
                     rosout_warnings=raw["rosout_warnings"]),
        bad_odom=raw["bad_odom"],
        diagnostics_history=[{k: d.get(k) for k in (
            "_sim", "feedback_live", "measured_apexes", "measured_rejected",
            "measured_rejected_non_finite", "measured_rejected_wrong_frame",
            "measured_rejected_stale", "measured_rejected_out_of_range", "resyncs",
            "faults", "overruns")} for d in raw["diagnostics"]],
        force_ref_mismatch_s=raw["force_ref_mismatch_s"],
    ), rtrace, ttrace


def print_summary(rep_: dict):
    s = rep_["summary"]
    p = rep_["parameters"]
    print(f"run_anchor: {p['control']}/{p['feedback']}: fell={rep_['fell']} "
          f"({rep_['fall_reason']}) strides={s['strides']} sim={rep_['sim_seconds']:.1f} s "
          f"wall={rep_['wall_seconds']:.1f} s realtime factor {rep_['realtime_factor']:.2f} "
          f"max |pitch| {s['max_pitch_deg'] or 0:.1f} deg")
    for sg in s["segments"]:
        print(f"  t>={sg['t_start']:.0f}s v_c={sg['commanded']:.3f}: {sg['strides']} strides, "
              f"within 2 % after {sg['settle_strides']}, RMS(last 10) "
              f"{100 * sg['rms_last10']:.2f} %, mean {sg['mean_speed_last10']:.3f} m/s")
    tc = s["template"]
    parts = []
    for k in ("contact_time", "period", "peak_leg_force"):
        v = tc[k]
        if v["max_rel"] is not None:
            parts.append(f"{k} max {100 * v['max_rel']:.1f} % ({100 * v['within_10pct']:.0f} % "
                         f"within 10 %, {v['missing']} unpaired)")
    z = tc["com_height_rms"]
    if z["max"] is not None:
        parts.append(f"CoM height RMS max {100 * z['max']:.2f} cm mean {100 * z['mean']:.2f} cm")
    print("  vs template: " + "; ".join(parts))
    for k in ("recovery_push",):
        if k in s:
            print(f"  {k}: {s[k]}")
    for r in s.get("recovery_steps", []):
        print(f"  recovery_step: {r}")
    o = rep_["outputs"]
    print(f"  node outputs non-finite: {o['non_finite']}; bad odom sent {rep_['bad_odom']['sent']};"
          f" node diagnostics rejected: "
          + ", ".join(f"{k}={v}" for k, v in rep_["node_diagnostics"].items()
                      if k.startswith("measured_rejected")))


def inner(a) -> int:
    import anchor_node
    import numpy as np

    feedback = a.feedback or ("resync" if a.control == "force" else "speed")
    if not (os.path.isfile(a.node_bin) and os.access(a.node_bin, os.X_OK)):
        print(f"run_anchor: node binary {a.node_bin} not found (cargo build --release, or "
              "--node-bin PATH)", file=sys.stderr)
        return 2
    three_d = a.robot == "monopod3d"
    if three_d:
        if a.step or a.inject_bad_odom:
            raise SystemExit("run_anchor: --step and --inject-bad-odom are for the planar robot")
        cfg3 = config3d_from_args(a)
    else:
        check_planar_args(a)
    # The ROS endpoints' configuration (the 3-D run reads leg_force, com_odom and /rosout too).
    cfg = anchor_node.AnchorConfig(domain_id=a.domain_id, check_outputs=True) if three_d \
        else anchor_node.config_from_args(a)
    out_dir = os.path.dirname(os.path.abspath(a.report))
    os.makedirs(out_dir, exist_ok=True)
    node_log = os.path.splitext(os.path.abspath(a.report))[0] + ".node.log"
    node_cmd, node_params = node_command(a, feedback)
    feedback = node_params["feedback"]
    env = dict(os.environ, ROS_DOMAIN_ID=str(a.domain_id))
    log = (lambda *_: None) if a.quiet else (lambda m: print(m, flush=True))

    procs = []
    rc = 0
    raw = None
    node_info = {}
    cpu = {}
    t_start = time.monotonic()
    # SIGTERM (e.g. a test harness's timeout) ends the run like SIGINT: children are stopped.
    signal.signal(signal.SIGTERM, _raise_interrupt)
    try:
        with open(node_log, "w") as nlog:
            node = subprocess.Popen(node_cmd, stdout=nlog, stderr=subprocess.STDOUT, env=env,
                                    preexec_fn=_die_with_parent)
            procs.append(node)
            io = anchor_node.RosIO(cfg)
            rec = None
            if a.bag:
                if os.path.exists(a.bag):
                    raise SystemExit(f"run_anchor: --bag {a.bag} exists")
                ready = tempfile.mktemp(prefix="qg_bag_ready_")
                rec = subprocess.Popen([sys.executable, os.path.join(HERE, "bag_recorder.py"),
                                        a.bag, "--ready-file", ready], env=env,
                                       preexec_fn=_die_with_parent)
                procs.append(rec)
                end = time.monotonic() + 30
                while not os.path.exists(ready) and time.monotonic() < end and rec.poll() is None:
                    time.sleep(0.05)
                if os.path.exists(ready):
                    os.unlink(ready)
            try:
                if rec is not None:
                    # The recorder subscribes to the anchor's topics and the node's before sim
                    # time starts, so the bag holds the whole run.
                    io.wait_for_node(cfg.startup_timeout)
                    io.wait_for_reader("anchor_bag_recorder", BAG_TOPICS, 60.0)
                cpu0, ncpu0 = time.process_time(), process_cpu_seconds(node.pid)
                if three_d:
                    import anchor_node3d
                    raw = anchor_node3d.run3d(cfg3, io=io, log=log)
                else:
                    raw = anchor_node.run(cfg, io=io, log=log)
                cpu["anchor_s"] = time.process_time() - cpu0
                n1 = process_cpu_seconds(node.pid)
                cpu["node_s"] = (n1 - ncpu0) if n1 is not None and ncpu0 is not None else None
            except anchor_node.NodeSilent as e:
                print(f"run_anchor: {e}", file=sys.stderr)
                rc = 2
            finally:
                io.close()
            node_info["alive_at_end"] = node.poll() is None
            if rec is not None:
                stop_process(rec, grace=30.0)
            node_info["exit_status"] = stop_process(node)
    except KeyboardInterrupt:
        rc = 130
    finally:
        for p in procs:
            stop_process(p)
    try:
        with open(node_log) as f:
            text = f.read()
        m = re.search(r"QG_SUMMARY (\{.*\})", text)
        if m:
            node_info["summary"] = json.loads(m.group(1))
        node_info["log_tail"] = text.splitlines()[-15:]
    except OSError:
        pass
    node_info["log"] = node_log
    if raw is None:
        return rc or 2
    if raw["error"] is not None and rc == 0:
        rc = 2
    if three_d:
        return finish3d(a, feedback, node_cmd, raw, node_info, cpu, t_start, rc)
    report, rtrace, ttrace = build_report(a, feedback, node_cmd, raw, node_info)
    add_run_costs(report, raw, cpu, t_start)
    with open(a.report, "w") as f:
        json.dump(_finite(report), f, indent=1, allow_nan=False, default=_json_default)
    if a.trace:
        np.savez_compressed(a.trace, robot=raw["robot_trace"], template=raw["template_trace"],
                            events=np.asarray(raw["events"], dtype=float))
    if a.figure:
        import anchor_report
        anchor_report.figure(a.figure, report, rtrace, ttrace)
    if not a.quiet:
        print_summary(report)
        print(f"run_anchor: report {a.report}" + (f", figure {a.figure}" if a.figure else "")
              + (f", bag {a.bag}" if a.bag else ""))
    return rc


def add_run_costs(report: dict, raw: dict, cpu: dict, t_start: float):
    """The run's wall time and the CPU time of both processes (all threads) per simulated
    second: what the anchoring costs."""
    report["wall_seconds_total"] = time.monotonic() - t_start
    sim = max(raw["sim_seconds"], 1e-9)
    report["cpu"] = dict(cpu, anchor_s_per_sim_s=cpu.get("anchor_s", 0.0) / sim,
                         node_s_per_sim_s=(cpu["node_s"] / sim) if cpu.get("node_s") is not None
                         else None)


def finish3d(a, feedback, node_cmd, raw, node_info, cpu, t_start, rc) -> int:
    """The 3-D run's report, figure, trace and animation."""
    import numpy as np

    import anchor_report3d as rep3

    report = rep3.build_report3d(raw, dict(robot=a.robot, control=a.control, feedback=feedback,
                                           node_command=node_cmd, max_lag_s=a.max_lag),
                                 node_info)
    add_run_costs(report, raw, cpu, t_start)
    with open(a.report, "w") as f:
        json.dump(_finite(report), f, indent=1, allow_nan=False, default=_json_default)
    if a.trace:
        np.savez_compressed(a.trace, robot=raw["robot_trace"], template=raw["template_trace"],
                            events=np.asarray(raw["events"], dtype=float))
    if a.figure:
        rep3.figure3d(a.figure, report, raw["template_trace"])
    if a.animation and raw["qpos"]:
        from offline_trial3d import _render_mujoco
        t0 = next((c[0] for c in raw["commands"] if c[0] > 0.0), 0.0)
        frames = raw["qpos"][int(t0 / 0.05):int(t0 / 0.05) + 120]
        try:
            _render_mujoco(a.animation, frames, 20)
            report["animation"] = "MuJoCo offscreen renderer"
        except Exception as e:  # noqa: BLE001 - any renderer failure: say so, keep the report
            report["animation"] = f"not rendered: {type(e).__name__}: {e}"
        print(f"run_anchor: animation {a.animation}: {report['animation']}")
    if not a.quiet:
        rep3.print_summary3d(report)
        print(f"run_anchor: report {a.report}" + (f", figure {a.figure}" if a.figure else ""))
    return rc


def _raise_interrupt(_sig, _frame):
    raise KeyboardInterrupt


def _json_default(o):
    import numpy as np

    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    raise TypeError(type(o))


def _finite(o):
    """Replaces non-finite floats by None (JSON has no NaN)."""
    if isinstance(o, float) and not math.isfinite(o):
        return None
    if isinstance(o, dict):
        return {k: _finite(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_finite(v) for v in o]
    return o


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    a = parse_args(argv)
    if os.environ.get(MARKER) != "1":
        reexec(a, argv)  # does not return
    return inner(a)


if __name__ == "__main__":
    sys.exit(main())
