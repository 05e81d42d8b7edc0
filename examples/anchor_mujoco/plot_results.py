#!/usr/bin/env python3
"""Figure of the offline results: robot against command and template.

Reads ``results/commands_impedance.json`` and ``results/commands_impedance_none.json`` (written
by acceptance.py) and runs a 6 s traced trial for the time-series panels. Writes
``results/anchor_offline.png``.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from offline_trial import TrialConfig, run_trial  # noqa: E402


def main():
    res = os.path.join(HERE, "results")
    fb = json.load(open(os.path.join(res, "commands_impedance.json")))
    nf = json.load(open(os.path.join(res, "commands_impedance_none.json")))
    tr = run_trial(TrialConfig(sim_seconds=6.0, trace=True))
    T = np.array(tr["trace"])
    sel = (T[:, 0] > 4.9) & (T[:, 0] < 6.0)
    T = T[sel]

    fig, ax = plt.subplots(4, 1, figsize=(10, 12))
    for r, lab, st in ((fb, "feedback: speed", "-"), (nf, "feedback: none", "--")):
        t = [s["t_apex"] for s in r["strides"]]
        ax[0].plot(t, [s["apex_speed"] for s in r["strides"]], st, label=f"robot, {lab}")
    ax[0].plot([s["t_apex"] for s in fb["strides"]],
               [s["commanded_speed"] for s in fb["strides"]], "k:", label="command")
    ax[0].set_ylabel("apex speed [m/s]")
    ax[0].set_xlabel("time [s]")
    ax[0].legend()
    ax[0].grid(True)
    ax[0].set_title("Impedance mode, ε = 30 m⁻², commands 5.46 → 5.0 → 5.8 → 4.6 m/s")

    ax[1].plot(T[:, 0], T[:, 2], label="robot CoM height")
    ax[1].plot(T[:, 0], T[:, 11], "--", label="template (resynced at each robot apex)")
    ax[1].set_ylabel("height [m]")
    ax[1].legend()
    ax[1].grid(True)
    ax[2].plot(T[:, 0], np.where(T[:, 13] > 0.5, T[:, 8], np.nan), label="robot leg force (stance)")
    ax[2].plot(T[:, 0], T[:, 12], "--", label="template leg force")
    ax[2].set_ylabel("force [N]")
    ax[2].legend()
    ax[2].grid(True)
    ax[3].plot(T[:, 0], np.degrees(T[:, 5]), label="torso pitch")
    ax[3].plot(T[:, 0], np.degrees(T[:, 6]), label="leg world angle")
    ax[3].plot(T[:, 0], np.degrees(T[:, 15]), ":", label="leg target (VBLA, retraction)")
    ax[3].set_ylabel("angle [deg]")
    ax[3].set_xlabel("time [s], 5.46 m/s")
    ax[3].legend()
    ax[3].grid(True)
    fig.tight_layout()
    out = os.path.join(res, "anchor_offline.png")
    fig.savefig(out, dpi=80)
    print(out)


if __name__ == "__main__":
    main()
