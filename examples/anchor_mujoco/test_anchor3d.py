"""Tests of the 3-D monopod and its template (pytest, offline; ~1-2 min, most of it the short run).

    .venv/bin/python -m pytest examples/anchor_mujoco/test_anchor3d.py -q
"""
import math
import os
import sys

import mujoco
import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from controller import vbla_angle  # noqa: E402
from offline_trial3d import (Trial3DConfig, circle_metrics, fit_circle,  # noqa: E402
                             push_recovery, run_trial3d)
from template import TemplateParams, next_apex, regulated_gait  # noqa: E402
from template3d import (HeadingController, TurnGait, next_apex3d,  # noqa: E402
                        steering_gain, vbla_direction3d)

P30 = TemplateParams(energy_regulation=30.0)


@pytest.fixture(scope="module")
def gait5():
    return regulated_gait(P30, 5.0)


def test_model_mass_leg_limits_friction():
    m = mujoco.MjModel.from_xml_path(os.path.join(HERE, "monopod3d.xml"))
    assert sum(m.body_mass) == pytest.approx(55.17, abs=1e-9)   # Table II
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    hip = d.site("imu").xpos
    foot = d.geom("foot")
    # Leg rest length: the foot sphere's lowest point 1 m below the hip (leg vertical, q = 0).
    assert hip[2] - (foot.xpos[2] - m.geom("foot").size[0]) == pytest.approx(1.0, abs=1e-12)
    # Whole-robot CoM at the hip with the leg vertical (as the planar robot).
    assert d.subtree_com[m.body("torso").id][2] == pytest.approx(hip[2], abs=1e-5)
    lim = {m.actuator(i).name: tuple(m.actuator_ctrlrange[i]) for i in range(m.nu)}
    assert lim == {"hip_roll": (-300.0, 300.0), "hip_pitch": (-300.0, 300.0),
                   "leg": (-3000.0, 3000.0)}
    assert m.geom("foot").friction[0] == pytest.approx(0.8)
    assert m.geom("floor").friction[0] == pytest.approx(0.8)
    assert m.jnt_type[m.joint("root").id] == mujoco.mjtJoint.mjJNT_FREE


@pytest.mark.parametrize("heading", [0.0, 1.0, -2.5])
def test_planar_case_equals_planar_template(gait5, heading):
    """φ = 0 at any heading: the 3-D stride is template.py's stride, to 1e-9."""
    q = P30.with_amplitude(gait5["delta"])
    v, h = gait5["speed"], gait5["apex_height"]
    a = next_apex(q, v, h)
    b = next_apex3d(q, (1.0, 2.0, h, v * math.cos(heading), v * math.sin(heading)), 0.0)
    assert b.speed == pytest.approx(a.speed, abs=1e-9)
    assert b.height == pytest.approx(a.height, abs=1e-9)
    assert b.period == pytest.approx(a.period, abs=1e-9)
    assert b.contact_time == pytest.approx(a.contact_time, abs=1e-9)
    assert b.t_touchdown == pytest.approx(a.t_touchdown, abs=1e-9)
    assert b.peak_force == pytest.approx(a.peak_force, rel=1e-9)
    assert b.heading_change == pytest.approx(0.0, abs=1e-12)
    # The stride stays in the vertical plane of the heading.
    dx, dy = b.state[0] - 1.0, b.state[1] - 2.0
    assert -math.sin(heading) * dx + math.cos(heading) * dy == pytest.approx(0.0, abs=1e-9)


def test_steering_laws():
    """Both laws give the VBLA at φ = 0; lean keeps the sagittal angle, azimuth the reach."""
    mu, g = 0.493, 9.81
    u0 = vbla_direction3d(mu, g, 5.0, 0.0, -0.8, 0.0, "lean")
    assert u0 == pytest.approx(vbla_direction3d(mu, g, 5.0, 0.0, -0.8, 0.0, "azimuth"))
    assert math.atan2(-u0[0], -u0[2]) == pytest.approx(vbla_angle(5.0, -0.8, mu, g))
    ul = vbla_direction3d(mu, g, 5.0, 0.0, -0.8, 0.2, "lean")
    assert ul[0] == pytest.approx(u0[0]) and math.atan2(ul[1], -ul[2]) == pytest.approx(0.2)
    ua = vbla_direction3d(mu, g, 5.0, 0.0, -0.8, 0.2, "azimuth")
    assert ua[2] == pytest.approx(u0[2]) and math.atan2(ua[1], ua[0]) == pytest.approx(0.2)
    with pytest.raises(ValueError):
        vbla_direction3d(mu, g, 5.0, 0.0, -0.8, 0.2, "yaw")


@pytest.mark.parametrize("steering", ["lean", "azimuth"])
def test_lossless_stride_conserves_energy(steering):
    """ε = 0 (a pure spring): the steered 3-D stride conserves ½m|v|² + m·g·z to 1e-8."""
    p = TemplateParams(energy_regulation=0.0)
    v, h = 5.46, 0.92
    st = next_apex3d(p, (0.0, 0.0, h, v, 0.0), 0.15, steering=steering)
    e0 = 0.5 * v * v + p.gravity * h
    e1 = 0.5 * st.speed ** 2 + p.gravity * st.height
    assert e1 == pytest.approx(e0, rel=1e-8)
    assert st.heading_change < -0.01   # a foot placed to the left turns the body right


def test_steady_turn_and_steering_gain(gait5):
    """The steady turn is a fixed point of the steered stride that turns by ψ̇·T; the steering
    map's slope matches finite differences of the heading change."""
    g = TurnGait.solve(P30, 5.0, 0.25, "lean")
    st = next_apex3d(P30.with_amplitude(g.delta), (0.0, 0.0, g.apex_height, 5.0, 0.0), g.phi,
                     steering="lean")
    assert st.speed == pytest.approx(5.0, abs=1e-8)
    assert st.height == pytest.approx(g.apex_height, abs=1e-8)
    assert st.heading_change == pytest.approx(0.25 * st.period, abs=1e-8)
    q = P30.with_amplitude(gait5["delta"])
    G = steering_gain(q, gait5["speed"], gait5["apex_height"], steering="lean")
    d = next_apex3d(q, (0, 0, gait5["apex_height"], gait5["speed"], 0), 1e-3,
                    steering="lean").heading_change / 1e-3
    assert G == pytest.approx(d, rel=1e-3) and G < 0


def test_heading_controller():
    hc = HeadingController(k_p=0.5, k_i=0.05)
    hc.advance(0.0, 0.0)
    assert hc.offset(1.0, 0.0, 0.0, -0.7, period=0.3) == 0.0   # on the line: no steering
    hc = HeadingController(k_p=0.5, k_i=0.0)
    hc.advance(0.0, 0.0)
    # Reference advanced 0.1 rad at 0.5 rad/s over 0.2 s; heading still 0: feed-forward plus
    # half the error, through the gain.
    phi = hc.offset(0.2, 0.0, 0.5, -0.7, phi_ff=-0.2)
    assert hc.psi_ref == pytest.approx(0.1)
    assert phi == pytest.approx(-0.2 + 0.5 * 0.1 / -0.7)


def test_fit_circle():
    th = np.linspace(0, 2 * np.pi, 30)
    a, b, r = fit_circle(3 + 10 * np.cos(th), -2 + 10 * np.sin(th))
    assert (a, b, r) == pytest.approx((3.0, -2.0, 10.0))


def test_short_scenario_turn_and_push():
    """CI scenario, 32 s: straight at 5 m/s, one circle at 0.5 rad/s (radius 10 m), straight,
    a 15 N·s sideways push at an apex. No fall, |roll|, |pitch| ≤ 15°, the circle's mean yaw
    rate within 2 % of the command, heading back within 5° of the line within 15 strides."""
    t_turn, t_circle = 3.0, 2 * math.pi / 0.5
    cfg = Trial3DConfig(sim_seconds=32.0, v0=5.0,
                        cmd_vel=[(t_turn, 5.0, 0.0, 0.5), (t_turn + t_circle, 5.0, 0.0, 0.0)],
                        pushes=[(24.0, 0.0, 15.0)])
    res = run_trial3d(cfg)
    assert not res["fell"], res["fall_reason"]
    st = res["strides"]
    assert len(st) >= 90
    assert max(s["roll_max_deg"] for s in st) <= 15.0
    assert max(s["pitch_max_deg"] for s in st) <= 15.0
    (circle,) = circle_metrics(st, t_turn, t_turn + t_circle + 1.0)
    assert circle["yaw_rate"] == pytest.approx(0.5, rel=0.02)
    assert circle["radius"] == pytest.approx(10.0, rel=0.05)
    # The whole turn: the heading advanced by 2π over the command's duration.
    before = next(s for s in reversed(st) if s["t_apex"] < t_turn)
    after = next(s for s in st if s["t_apex"] > t_turn + t_circle + 3.0)
    assert after["heading"] - before["heading"] == pytest.approx(2 * math.pi, rel=0.02)
    (push,) = push_recovery(res)
    assert push["strides_until_within_5deg"] is not None
    assert push["strides_until_within_5deg"] <= 15
