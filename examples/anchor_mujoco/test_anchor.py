"""Unit tests of the anchoring pieces (pytest; fast, no long simulations).

    /work/venvs/anchor/bin/python -m pytest examples/anchor_mujoco/test_anchor.py -q
"""
import math
import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from controller import (AnchorController, ForceReference, RobotState,  # noqa: E402
                        StrideParams, predict_touchdown, vbla_angle)
from offline_trial import (TrialConfig, build_model, delta_for_stride,  # noqa: E402
                           floor_height, floor_profile, run_trial)
from template import TemplateParams, fixed_point  # noqa: E402

MARATHON = TemplateParams()


def stride_params(delta=0.1219, p=MARATHON):
    return StrideParams(leg_length=p.leg_length, stiffness=p.stiffness, damping=p.damping,
                        amplitude=delta, vbla_mu=p.vbla_mu, gravity=p.gravity)


def state(**kw):
    base = dict(t=0.0, hip_x=0.0, hip_z=0.92, com_vx=5.46, com_vz=0.0, pitch=0.0,
                pitch_rate=0.0, hip=0.0, hip_rate=0.0, leg_s=0.0, leg_sd=0.0, foot_force=0.0,
                foot_z=0.025)
    base.update(kw)
    return RobotState(**base)


def test_template_reproduces_table_iii():
    """Fixed point of the marathon gait, eps = 5 (paper: 5.461 m/s, T* = 346 ms)."""
    z, st = fixed_point(MARATHON)
    assert z[0] == pytest.approx(5.461, abs=3e-3)   # CLI: 5.4632
    assert st.period == pytest.approx(0.346, abs=1e-3)
    assert st.contact_time == pytest.approx(0.176, abs=1e-3)
    assert st.peak_force == pytest.approx(1725.5, rel=2e-3)


def test_vbla_angle_matches_paper_touchdown_angle():
    """Eq. (13) at the marathon touchdown velocity: 62.2 deg to the horizontal (Table III)."""
    phi = vbla_angle(5.461, -0.835, 0.493, 9.81)
    assert 90.0 - math.degrees(-phi) == pytest.approx(62.24, abs=0.05)


def test_predict_touchdown_matches_template():
    """The robot's touchdown prediction is the template's guard: same time from the apex."""
    z, st = fixed_point(MARATHON)
    t = predict_touchdown(z[1], z[0], 0.0, 0.0, 1.0, 0.493, 9.81)
    assert t == pytest.approx(st.t_touchdown, abs=1e-9)


def test_stance_params_latched_at_touchdown():
    """δ changed by the node inside the robot's stance must not change the leg force."""
    c = AnchorController("impedance")
    p1 = stride_params(0.12)
    c.reset(state(), p1)
    c.step(state(t=0.1, foot_force=100.0, com_vz=-0.8), p1)          # touchdown
    assert c.phase == "stance"
    s_mid = state(t=0.15, leg_s=0.12, leg_sd=0.3, foot_force=1500.0)
    f1, _ = c.step(s_mid, p1)
    f2, _ = c.step(s_mid, stride_params(0.07))                       # node changed δ
    assert f1 == f2
    x = 0.12
    expect = p1.stiffness * x + p1.damping * (x ** 4 / 0.12 ** 2 - x ** 2) * 0.3
    assert f1 == pytest.approx(expect)


def test_force_mode_tracks_reference_and_falls_back():
    c = AnchorController("force")
    p = stride_params()
    c.reset(state(), p)
    c.step(state(t=0.1, foot_force=100.0), p)
    s_mid = state(t=0.15, leg_s=0.10, leg_sd=0.2, foot_force=1500.0)
    f, _ = c.step(s_mid, p, ForceReference(1200.0, 0.10, 0.2, True))
    assert f == pytest.approx(1200.0)
    # reference in flight while the robot stands: the template's law on the robot's own leg
    f, _ = c.step(s_mid, p, ForceReference(0.0, 0.0, 0.0, False))
    x = 0.10
    assert f == pytest.approx(p.stiffness * x + p.damping * (x ** 4 / p.amplitude ** 2
                                                                 - x ** 2) * 0.2)
    assert c.ref_mismatch_ticks == 1


def test_delta_for_stride_deadbeat_integral_and_clamps():
    gait = dict(delta_ff=0.12, v_star=5.46, h_star=0.92, J0=[0.83, 0.54], b=5.3,
                alpha=0.0551)
    # At the fixed point with zero error: δ = δ_ff, integral unchanged.
    d, i = delta_for_stride(5.46, 0.92, 5.46, gait, 0.0, 0.05)
    assert d == pytest.approx(0.12) and i == 0.0
    # Deadbeat: predicted = v* + J0·dz; Δδ = (v_c − predicted)/b.
    d, i = delta_for_stride(5.40, 0.93, 5.46, gait, 0.0, 0.05)
    pred = 5.46 + 0.83 * (-0.06) + 0.54 * 0.01
    assert i == pytest.approx(0.05 * 0.06 / 5.3)
    assert d == pytest.approx(0.12 + (5.46 - pred) / 5.3 + i)
    # Clamps: ±0.6·δ_ff on the total, integral clamped, floor 1.1·α.
    d, i = delta_for_stride(9.0, 0.92, 5.46, gait, 0.0, 10.0)
    assert i == pytest.approx(-0.072) and d == pytest.approx(max(0.048, 1.1 * 0.0551))
    d, _ = delta_for_stride(2.0, 0.92, 5.46, gait, 0.0, 0.0)
    assert d == pytest.approx(0.192)


def test_floor_profile_and_model():
    segs = floor_profile([(10.0, -0.05), (20.0, 0.03)])
    assert floor_height(segs, 5.0) == 0.0
    assert floor_height(segs, 15.0) == pytest.approx(-0.05)
    assert floor_height(segs, 25.0) == pytest.approx(-0.02)
    m = build_model([(10.0, -0.05)])
    assert sum(m.body_mass) == pytest.approx(55.17)


def test_short_run_does_not_fall():
    """3 s at the marathon gait: no fall, apex speed near 5.46 m/s (smoke test)."""
    res = run_trial(TrialConfig(sim_seconds=3.0))
    assert not res["fell"]
    assert abs(res["strides"][-1]["apex_speed"] - 5.46) < 0.1


# ---------------------------------------------------------------------------------------------
# Phase 2 (through ROS 2): the report's template strides, the CDR codec, the bad-odom schedule.
# ---------------------------------------------------------------------------------------------

import numpy as np  # noqa: E402

import anchor_report as rep  # noqa: E402
import cdr  # noqa: E402
from anchor_node import BadOdom, parse_bad_odom  # noqa: E402


def ev(t, kind, x=0.0, z=0.9, vx=5.0, vz=0.0, stride=0):
    return (t, kind, stride, x, z, vx, vz, 0.0, 0.0, 0.0, 0.0)


def template_trace(rows):
    return rep.as_table(rows, rep.TEMPLATE_COLS)


def test_template_stances_apex_from_event_or_liftoff():
    """Stance = TOUCHDOWN..LIFTOFF; apex = the next APEX, or (RESYNC first) the ballistic
    apex of the liftoff state; start = the latest APEX/RESYNC before the touchdown."""
    g = 9.81
    events = [ev(0.00, rep.RESYNC), ev(0.08, rep.TOUCHDOWN), ev(0.26, rep.LIFTOFF, z=0.88, vz=0.8),
              ev(0.3415, rep.APEX, z=0.9126, vx=5.1),
              ev(0.43, rep.TOUCHDOWN), ev(0.61, rep.LIFTOFF, z=0.88, vx=5.2, vz=0.9),
              ev(0.65, rep.RESYNC)]
    # Template force samples: a stance hump, the peak inside the first stance is 2000 N.
    rows = []
    for k in range(700):
        t = k * 1e-3
        inside = 0.08 <= t <= 0.26 or 0.43 <= t <= 0.61
        f = 2000.0 * math.sin(math.pi * ((t - 0.08) / 0.18 if t < 0.3 else (t - 0.43) / 0.18)) \
            if inside else 0.0
        rows.append((t, 0, 0.9, 5, 0, 1.0 if inside else 0.0, f, 0, 0.12, 5.0, 0))
    st = rep.template_stances(list(reversed(events)), template_trace(rows), gravity=g)
    assert len(st) == 2
    a, b = st
    assert a["contact_time"] == pytest.approx(0.18) and a["t_start"] == 0.0
    assert a["apex_source"] == "event" and a["apex_speed"] == 5.1
    assert a["period"] == pytest.approx(0.3415)
    assert a["peak_leg_force"] == pytest.approx(2000.0, rel=1e-3)
    # Second stance: resynced before its apex -> ballistic apex of the liftoff state.
    assert b["apex_source"] == "liftoff" and b["t_start"] == 0.3415
    assert b["t_apex"] == pytest.approx(0.61 + 0.9 / g)
    assert b["apex_height"] == pytest.approx(0.88 + 0.9 ** 2 / (2 * g))
    assert b["apex_speed"] == 5.2


def test_attach_template_pairs_nearest_touchdown_and_com_rms():
    stances = [dict(t_touchdown=t, apex_speed=5.0 + i, period=0.35, contact_time=0.18,
                    peak_leg_force=2000.0, apex_height=0.92, t_apex=t + 0.27,
                    apex_source="event") for i, t in enumerate((0.08, 0.43, 0.78))]
    strides = [dict(t_touchdown=0.45, t_apex=0.72, period=0.36),
               dict(t_touchdown=1.5, t_apex=1.8, period=0.36)]      # no template near
    rep.attach_template(strides, stances)
    assert strides[0]["template"]["apex_speed"] == 6.0
    assert strides[1]["template"]["apex_speed"] is None
    # CoM height RMS over the stride on common millisecond stamps: robot 1 cm above.
    t = np.arange(0, 2000) * 1e-3
    rt = {c: np.zeros_like(t) for c in rep.ROBOT_COLS}
    rt["t"], rt["z"], rt["floor_est"] = t, np.full_like(t, 0.95), np.full_like(t, 0.04)
    tt = {c: np.zeros_like(t) for c in rep.TEMPLATE_COLS}
    tt["t"], tt["z"] = t, np.full_like(t, 0.90)
    rep.attach_com_height_rms(strides[:1], rt, tt)
    assert strides[0]["template"]["com_height_rms"] == pytest.approx(0.01)


def test_segment_metrics_and_recovery():
    def s(t, v, vc):
        return dict(t_apex=t, apex_speed=v, commanded_speed=vc, pitch_max_deg=3.0, x_apex=5 * t)
    st = [s(0.35 * i, 5.46, 5.46) for i in range(1, 20)]
    st += [s(10 + 0.35 * i, v, 5.0) for i, v in enumerate([5.4, 5.2, 5.05] + [5.0] * 15)]
    seg = rep.segment_metrics(st, [(0.0, 5.46), (10.0, 5.0)])
    assert [x["settle_strides"] for x in seg] == [1, 3]   # 5.4, 5.2 out; 5.05 in
    assert seg[1]["rms_last10"] == pytest.approx(0.0)
    r = rep.recovery(st, t_event=10.0)
    assert r["strides_to_2pct"] == 2 and r["max_dev"] == pytest.approx(0.08)


def test_bad_odom_schedule():
    b = BadOdom(parse_bad_odom(["1:0.5:nan", "3:1:mixed"]))
    assert b.kind_at(0.9) is None and b.kind_at(1.2) == "nan" and b.kind_at(1.6) is None
    assert [b.kind_at(3.0 + 0.001 * i) for i in range(4)] == ["stale", "frame", "nan", "stale"]


def test_cdr_gait_state_parse():
    """The fixed-layout parser against a hand-built CDR GaitState (any frame_id length)."""
    import struct
    for frame in ("odom", "w", "world_frame_x"):
        vals = [0.5 + i for i in range(len(cdr.GAIT_STATE_FLOATS))]
        raw = frame.encode() + b"\x00"
        body = struct.pack("<iII", 12, 345, len(raw)) + raw
        body += b"\x01"                                 # phase
        body += b"\x00" * ((-len(body)) % 8)            # align uint64
        body += struct.pack("<Q", 77) + struct.pack(f"<{len(vals)}d", *vals)
        v = cdr.parse_gait_state(cdr.ENCAPSULATION + body)
        assert (v.stamp_ns, v.frame_id, v.phase, v.stride_index) == (12_000_000_345, frame, 1, 77)
        assert v.floats == tuple(vals) and v.amplitude == vals[18] and v.robot_amplitude == vals[25]
        assert v.robot_steering_offset == vals[30] and v.leg_dir_z == vals[33]


def test_cdr_matches_rclpy():
    """Odometry/Clock writers and the GaitState parser against rclpy's own (de)serialization
    (run in the ROS venv with our colcon-built messages; skipped elsewhere)."""
    ser = pytest.importorskip("rclpy.serialization")
    try:
        from nav_msgs.msg import Odometry
        from quartic_gait.msg import GaitState
        from rosgraph_msgs.msg import Clock
    except ImportError as e:
        pytest.skip(f"ROS message types not importable: {e}")
    m = ser.deserialize_message(cdr.OdometryWriter("odom").pack(123_456_789_012, 1.5, 0.9, 5.4,
                                                                -0.3, y=-2.5, vy=0.7), Odometry)
    assert (m.header.stamp.sec, m.header.stamp.nanosec, m.header.frame_id, m.child_frame_id) == \
        (123, 456_789_012, "odom", "com")
    p, q, v = m.pose.pose.position, m.pose.pose.orientation, m.twist.twist.linear
    assert (p.x, p.y, p.z, q.w, v.x, v.y, v.z) == (1.5, -2.5, 0.9, 1.0, 5.4, 0.7, -0.3)
    assert not any(m.pose.covariance) and not any(m.twist.covariance)
    c = ser.deserialize_message(cdr.ClockWriter().pack(5_000_000_001), Clock)
    assert (c.clock.sec, c.clock.nanosec) == (5, 1)
    g = GaitState()
    g.header.frame_id, g.header.stamp.sec, g.header.stamp.nanosec = "odom", 7, 9
    g.phase, g.stride_index = 1, 42
    g.com_position.z, g.force.x, g.amplitude, g.last_apex_speed = 0.92, -3.0, 0.1215, 5.46
    g.robot_amplitude = 0.1301
    g.heading, g.robot_steering_offset, g.leg_direction.y = 6.5, -0.21, 0.125
    v = cdr.parse_gait_state(ser.serialize_message(g))
    assert (v.stamp_ns, v.frame_id, v.phase, v.stride_index) == (7_000_000_009, "odom", 1, 42)
    assert (v.com_z, v.force_x, v.amplitude, v.last_apex_speed) == (0.92, -3.0, 0.1215, 5.46)
    assert v.robot_amplitude == 0.1301
    assert (v.heading, v.robot_steering_offset, v.leg_dir_y) == (6.5, -0.21, 0.125)
