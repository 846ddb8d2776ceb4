#!/usr/bin/python3
"""Figures of docs/sim.md "Kinect model" from the JSON of examples/kinect_statistics.cpp.

  build/examples/example_kinect_statistics ../shared/data/kinect-frames --images docs/images > k.json
  /usr/bin/python3 scripts/plot_kinect_statistics.py k.json docs/images
"""
import json
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

doc = json.load(open(sys.argv[1]))
out = sys.argv[2]

fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
for kind, style in (("real", "o-"), ("sim", "s--")):
    for i, f in enumerate(doc[kind]):
        z = [r["z"] for r in f["local_noise"]]
        s = [r["median_std_mm"] for r in f["local_noise"]]
        ax[0].plot(z, s, style, color="C0" if kind == "real" else "C1", alpha=0.8,
                   label=("real Kinect frames" if kind == "real" else "mop Kinect model") if i == 0 else None)
        zr = [r["z"] for r in f["plane_residual"]]
        sr = [r["robust_std_mm"] for r in f["plane_residual"]]
        ax[1].plot(zr, sr, style, color="C0" if kind == "real" else "C1", alpha=0.8,
                   label=("real" if kind == "real" else "model") if i == 0 else None)
fb, sd, step = 525 * 0.075, 0.045, 0.125
zz = [0.6 + 0.02 * k for k in range(66)]
ax[0].plot(zz, [1000 * math.sqrt((z * z / fb) ** 2 * (sd * sd + step * step / 12) + 0.001 ** 2 / 12) for z in zz],
           ":", color="k", label="z²/(f·b)·√(σ_d² + step²/12) ⊕ 1 mm/√12")
ax[0].set_xlabel("depth z [m]")
ax[0].set_ylabel("noise on the floor [mm]")
ax[0].set_title("local noise (12×12 px plane fits, median)")
ax[0].legend(fontsize=8)
ax[1].set_xlabel("depth z [m]")
ax[1].set_ylabel("robust std of the floor-plane residual [mm]")
ax[1].set_title("residual of one plane over the floor")
ax[1].legend(fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(out, "kinect_noise.png"), dpi=90)

fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
for kind, color in (("real", "C0"), ("sim", "C1")):
    w = [r for f in doc[kind] for r in f["edge_runs"]]
    ax[0].scatter([r[1] for r in w], [r[0] for r in w], s=10, alpha=0.5, color=color,
                  label="real" if kind == "real" else "model")
mx = max(r[1] for k in ("real", "sim") for f in doc[k] for r in f["edge_runs"])
ax[0].plot([0, mx], [0, mx], ":", color="k", label="f·5 cm·(1/z_near − 1/z_far)")
ax[0].set_xlabel("predicted shadow width, device geometry [px]")
ax[0].set_ylabel("missing run beside a depth jump [px]")
ax[0].set_title("holes at depth edges")
ax[0].legend(fontsize=8)
labels, right, left, other = [], [], [], []
for kind in ("real", "sim"):
    for i, f in enumerate(doc[kind]):
        m = f["missing"]
        labels.append(f"{kind} {i}")
        right.append(m["edge_run_pixels_right_of_near"])
        left.append(m["edge_run_pixels_left_of_near"])
        other.append(m["other_inner_run_pixels"])
x = range(len(labels))
ax[1].bar([k - 0.25 for k in x], right, 0.25, label="edge holes right of the near side")
ax[1].bar(list(x), left, 0.25, label="edge holes left of the near side")
ax[1].bar([k + 0.25 for k in x], other, 0.25, label="other holes inside the image")
ax[1].set_xticks(list(x))
ax[1].set_xticklabels(labels, fontsize=8)
ax[1].set_ylabel("missing pixels (inside the border band)")
ax[1].legend(fontsize=7)
fig.tight_layout()
fig.savefig(os.path.join(out, "kinect_holes.png"), dpi=90)
