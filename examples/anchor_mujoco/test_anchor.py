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
from template import TemplateParams, fixed_point, next_apex  # noqa: E402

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
