#!/usr/bin/env bash
# real_mosd_shapes.sh OUT [PRESET INSTANCES VIEWS SEED]: the shape-category transfer experiment of
# docs/categorization.md ("Round objects"). Renders PRESET (default shapes) with the Kinect model
# and every randomisation, runs the 2-split quick protocol on it, and classifies the 76 labelled
# real objects of the mOSD learn half (boxes: learn0-16, cylindric objects: learn33-44) with a
# model trained only on the synthetic views; prints one line of results. INSTANCES (per class)
# defaults to 160: 320 objects did better than 40 or 80 on every seed (docs/categorization.md, "Larger
# synthetic training sets").
# MOP (default: mop on PATH) is the binary; SHARED (default: ../shared beside the repository) the
# shared data folder.
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 OUT [PRESET INSTANCES VIEWS SEED]" >&2; exit 2; }
OUT=$1 PRESET=${2:-shapes} INST=${3:-160} VIEWS=${4:-12} SEED=${5:-1}
MOP=${MOP:-mop}
SHARED=${SHARED:-$(cd "$(dirname "$0")/../.." && pwd)/shared}
LEARN=$SHARED/data/mosd/learn
[ -d "$LEARN" ] || { echo "$0: no mOSD learn clouds in $LEARN (set SHARED)" >&2; exit 1; }
mkdir -p "$OUT/mosd/boxes" "$OUT/mosd/cylinders"
for i in $(seq 0 16); do ln -sf "$LEARN/learn$i.pcd" "$OUT/mosd/boxes/"; done
for i in $(seq 33 44); do ln -sf "$LEARN/learn$i.pcd" "$OUT/mosd/cylinders/"; done
"$MOP" --quiet synth turntable --preset "$PRESET" --instances "$INST" --views "$VIEWS" \
  --sensor kinect --randomize all --seed "$SEED" --out "$OUT/ds"
"$MOP" --quiet experiment categorization --dataset "$OUT/ds" --out "$OUT/out" --quick --splits 2 \
  --no-curves --real-mosd "$OUT/mosd" --real-classes 'boxes=box;cylinders=cylinder' --json \
  > "$OUT/summary.json"
python3 - "$OUT" <<'PY'
import json, sys
d = sys.argv[1]
r = json.load(open(d + "/out/categorization.json"))["real"]
s = json.load(open(d + "/summary.json"))
pc = ", ".join(f"{k} {100 * v:.1f}" for k, v in sorted(r["per_class"].items()))
print(f"{d}: synthetic 2d+3d {100 * s['modes']['2d+3d']['accuracy']:.1f}, "
      f"real 2d+3d {100 * r['accuracy']:.1f} ({pc}), real 3d {100 * r['modes']['3d']['accuracy']:.1f}, "
      f"ESF+SVM {100 * r['peers']['pcl_esf_svm']['accuracy']:.1f}, gap {r['domain_gap']['mean_mmd2']:.4f}")
PY
