#!/usr/bin/env python3
"""Train mop's composite classifier on simulated table-top scenes, then label real Kinect clouds.

Notebook-style walk-through of the Python module (docs/python.md):
  1. render table-top scenes with the simulated Kinect (mop.sim.TableTopRig), boxes and cylinders;
  2. segment each scene (mop.scene.segment) and keep candidates that are one object;
  3. turn them into object views, compute descriptors into a feature file (mop.features.extract);
  4. train the composite classifier (mop.classify.train);
  5. segment real mOSD clouds and label their candidates with it (model=...), scored against the
     cloud's ground truth (mOSD learn 0-16: boxes, 33-44: cylinders).

  PYTHONPATH=build/python /usr/bin/python3 examples/python/train_sim_label_real.py \\
      --data ../shared/data --out /tmp/mop-py-example
"""

import argparse
import os
import sys
import time

import numpy as np

import mop

DESCRIPTORS = ["color", "d2", "shape_index", "depth_buffer"]


def simulated_views(scenes_per_kind, seed):
    """Object views of single-object candidates of simulated scenes, with the object's shape as
    the category."""
    views = []
    for kind in ["boxes", "cylinders"]:
        rig = mop.sim.TableTopRig(kind)
        for i in range(scenes_per_kind):
            s = rig.render(i, seed=seed + i)
            objects = {o["label"]: o for o in s["objects"]}
            for cand in mop.scene.segment(s["xyz"], s["rgb"], s["width"], s["height"]):
                labels, counts = np.unique(s["label"][cand["points"]], return_counts=True)
                best = labels[np.argmax(counts)]
                if best not in objects or counts.max() < 0.8 * len(cand["points"]):
                    continue  # table, background or several objects: not a clean example
                o = objects[best]
                v = mop.scene.candidate_view(s["xyz"], s["rgb"], s["width"], s["height"], cand,
                                             camera=s["camera"], seed=len(views))
                v["category"] = o["shape"]
                v["instance"] = "%s-%d-%s" % (kind, i, o["name"])
                views.append(v)
    return views


def mosd_truth(name):
    n = int(name.replace("learn", "").replace(".pcd", ""))
    return "box" if n <= 16 else "cylinder" if n >= 33 else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default=os.path.join(os.path.dirname(__file__), "../../../shared/data"))
    ap.add_argument("--out", default="/tmp/mop-py-example")
    ap.add_argument("--scenes", type=int, default=8, help="simulated scenes per kind")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--real", nargs="*", default=["learn2.pcd", "learn9.pcd", "learn35.pcd",
                                                  "learn42.pcd"])
    a = ap.parse_args()
    mosd = os.path.join(a.data, "mosd", "learn")
    if not os.path.isdir(mosd):
        print("%s not found: give the real data with --data (../shared/data)" % mosd,
              file=sys.stderr)
        return 77  # ctest: skipped
    os.makedirs(a.out, exist_ok=True)
    print("mop", mop.__version__)

    t0 = time.time()
    views = simulated_views(a.scenes, a.seed)
    cats = sorted({v["category"] for v in views})
    print("simulation: %d object views (%s) in %.1f s" % (
        len(views), ", ".join("%s %d" % (c, sum(v["category"] == c for v in views)) for c in cats),
        time.time() - t0))

    t0 = time.time()
    feat = os.path.join(a.out, "sim.mopfeat")
    mop.features.extract(views, feat, names=DESCRIPTORS)
    model = os.path.join(a.out, "sim.mopmodel")
    clf = mop.classify.train(feat, model, quick=True, seed=a.seed)
    print("trained %s on %s (%s) in %.1f s" % (model, ", ".join(clf.classes), clf.mode,
                                             time.time() - t0))

    right = total = 0
    for name in a.real:
        c = mop.io.read_pcd(os.path.join(a.data, "mosd", "learn", name))
        cands = mop.scene.segment(c["xyz"], c["rgb"], c["width"], c["height"], model=clf)
        truth = mosd_truth(name)
        for k, cand in enumerate(cands):
            # the candidate's mOSD object: the most common object label (>= 20) among its points
            lab = c["label"][cand["points"]]
            obj = lab[lab >= 20]
            tag = ""
            if truth and len(obj) > 0.5 * len(lab):
                total += 1
                right += cand["label"] == truth
                tag = "  (truth: %s)" % truth
            print("%s #%d: %5d points  %s (%.2f)%s" % (name, k, len(cand["points"]), cand["label"],
                                                       cand["confidence"], tag))
    if total:
        print("real candidates labelled right: %d of %d" % (right, total))


if __name__ == "__main__":
    sys.exit(main())
