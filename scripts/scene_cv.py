#!/usr/bin/env python3
"""Threshold choice for the table-top segmentation (docs/scene.md, "Choosing the defaults").

Each configuration is named after its flags; "meanshift-8" is the dissertation's pipeline
(`--plain`), "default" the default of the current build (since issue 16's second round: the support
split's faces in pieces and the neck cut with a concavity test; "cues-6-flat05-fp92" was the
first round's default, whose flags today also turn the neck cut on).

Runs `mop eval-seg DIR --json --no-peers` for every candidate configuration on every data
folder given (the mOSD learn half and synthetic `mop synth tabletop` folders), caches the JSON
in --work, and reports:

  * leave-one-subset-out cross-validation on mOSD learn: for each subset (boxes, stacked,
    occluded, cylindrical), the configuration with the best pooled recall (ties: mean IoU) on
    the *other three* is chosen, and its recall on the held-out subset is reported;
  * every configuration's recall per subset on every folder (synthetic folders made with seeds
    that were not used for the choice are the test: pass them with --test).

Usage:
  scripts/scene_cv.py --mop build/apps/mop/mop --learn ../shared/data/mosd/learn \
      --dev DIR [DIR…] --test DIR [DIR…] --work /tmp/scene_cv [--markdown]
"""
import argparse
import json
import os
import subprocess
import sys

# Candidate configurations: name -> eval-seg flags.
CONFIGS = {
    "meanshift-8": ["--plain"],
    "meanshift-6": ["--plain", "--bandwidth", "0.06"],
    "convex-6": ["--plain", "--convex-merge", "--bandwidth", "0.06"],
    "convex-8": ["--plain", "--convex-merge", "--bandwidth", "0.08"],
    "cues-8": ["--cues", "--bandwidth", "0.08", "--color-edge", "0"],
    "cues-6": ["--cues", "--bandwidth", "0.06", "--color-edge", "0"],
    "cues-7": ["--cues", "--bandwidth", "0.07", "--color-edge", "0"],
    "cues-6-h10": ["--cues", "--bandwidth", "0.06", "--roi-min-height", "0.01", "--color-edge", "0"],
    "cues-6-veto05": ["--cues", "--bandwidth", "0.06", "--color-edge", "0.05", "--color-edge-veto"],
    "cues-6-veto08": ["--cues", "--bandwidth", "0.06", "--color-edge", "0.08", "--color-edge-veto"],
    "cues-6-veto12": ["--cues", "--bandwidth", "0.06", "--color-edge", "0.12", "--color-edge-veto"],
    "cues-8-veto08": ["--cues", "--bandwidth", "0.08", "--color-edge", "0.08", "--color-edge-veto"],
    "cues-6-flat05": ["--cues", "--bandwidth", "0.06", "--color-edge", "0.05"],
    "cues-6-flat08": ["--cues", "--bandwidth", "0.06", "--color-edge", "0.08"],
    "cues-6-flat12": ["--cues", "--bandwidth", "0.06", "--color-edge", "0.12"],
    "cues-8-flat08": ["--cues", "--bandwidth", "0.08", "--color-edge", "0.08"],
    "cues-6-flat05-fp92": ["--cues", "--bandwidth", "0.06", "--color-edge", "0.05", "--footprint-split"],
    "cues-6-flat05-fp85": ["--cues", "--bandwidth", "0.06", "--color-edge", "0.05", "--footprint-split",
                           "--footprint-solidity", "0.85"],
    "cues-6-flat05-fp92-neck50": ["--cues", "--bandwidth", "0.06", "--color-edge", "0.05", "--footprint-split",
                                  "--footprint-neck", "0.5"],
    "cues-6-flat05-fp92-neck60": ["--cues", "--bandwidth", "0.06", "--color-edge", "0.05", "--footprint-split",
                                  "--footprint-neck", "0.6"],
    # Issue 16, second round (support faces in pieces, neck cut with a concavity test):
    "default": [],
    "default-no-neck": ["--footprint-neck", "0"],
    "default-neck-alone": ["--footprint-neck-concave", "0"],
    "default-neck60": ["--footprint-neck", "0.6"],
    "default-neck50-cc30": ["--footprint-neck-concave", "0.3"],
    "default-neck50-cc70": ["--footprint-neck-concave", "0.7"],
    "default-8cm": ["--bandwidth", "0.08"],
    "default-veto05": ["--color-edge-veto"],
}


def run(mop, folder, name, flags, work):
    tag = os.path.normpath(os.path.abspath(folder)).strip("/").replace("/", "_")
    out = os.path.join(work, f"{tag}__{name}.json")
    if not os.path.exists(out):
        r = subprocess.run([mop, "-q", "eval-seg", folder, "--json", "--no-peers"] + flags,
                           capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"eval-seg {folder} {flags}: {r.stderr}")
        tmp = out + ".tmp"
        with open(tmp, "w") as f:
            f.write(r.stdout)
        os.replace(tmp, out)
    with open(out) as f:
        return json.load(f)["summary"]


def pooled(summary, subsets):
    objects = sum(summary[s]["objects"] for s in subsets if s in summary)
    found = sum(summary[s]["found"] for s in subsets if s in summary)
    iou = sum(summary[s]["mean_iou"] * summary[s]["objects"] for s in subsets if s in summary)
    return (found / objects if objects else 0.0, iou / objects if objects else 0.0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mop", required=True)
    ap.add_argument("--learn", required=True)
    ap.add_argument("--dev", nargs="*", default=[])
    ap.add_argument("--test", nargs="*", default=[])
    ap.add_argument("--work", required=True)
    ap.add_argument("--configs", nargs="*", default=list(CONFIGS))
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    learn = {c: run(args.mop, args.learn, c, CONFIGS[c], args.work) for c in args.configs}
    subsets = ["boxes", "stacked", "occluded", "cylindrical"]

    print("### Leave-one-subset-out on mOSD learn (recall at IoU >= 0.5)\n")
    print("| held out | chosen on the other three | its recall there | recall on the held-out subset |")
    print("|---|---|---|---|")
    for held in subsets:
        rest = [s for s in subsets if s != held]
        best = max(args.configs, key=lambda c: pooled(learn[c], rest))
        print(f"| {held} | {best} | {pooled(learn[best], rest)[0]:.3f} | {pooled(learn[best], [held])[0]:.3f} |")

    dev = {f: {c: run(args.mop, f, c, CONFIGS[c], args.work) for c in args.configs} for f in args.dev}
    test = {f: {c: run(args.mop, f, c, CONFIGS[c], args.work) for c in args.configs} for f in args.test}

    def kinds(summaries):
        return [k for k in summaries if k not in ("all", "other")]

    def score_all(c):
        """The choice: the worst recall over the mOSD learn subsets and the dev kinds (the goals
        are per kind), ties broken by the mean of those recalls."""
        s = [pooled(learn[c], [k])[0] for k in subsets]
        for f in dev:
            s += [pooled(dev[f][c], [k])[0] for k in kinds(dev[f][c])]
        return (min(s), sum(s) / len(s))

    print("\n### Every configuration (recall per subset; mean IoU in the last column)\n")
    cols = [("learn", s) for s in subsets] + [(f, k) for f in args.dev for k in kinds(dev[f][args.configs[0]])] \
        + [(f, k) for f in args.test for k in kinds(test[f][args.configs[0]])]
    header = " | ".join(("learn " if f == "learn" else ("dev " if f in dev else "test ")) + k for f, k in cols)
    print(f"| configuration | {header} | choice score (worst, mean recall on learn + dev) |")
    print("|---" * (len(cols) + 2) + "|")
    for c in args.configs:
        vals = []
        for f, k in cols:
            src = learn[c] if f == "learn" else (dev[f][c] if f in dev else test[f][c])
            vals.append(f"{src[k]['recall']:.3f}" if k in src else "-")
        sc = score_all(c)
        print(f"| {c} | " + " | ".join(vals) + f" | {sc[0]:.3f}, {sc[1]:.3f} |")
    best = max(args.configs, key=score_all)
    print(f"\nChosen on learn + dev: **{best}**")


if __name__ == "__main__":
    main()
