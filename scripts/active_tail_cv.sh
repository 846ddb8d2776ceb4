#!/usr/bin/env bash
# The cross-validation of the particle filter's observation tail ν and re-drawn share
# (docs/active.md, "Round 16"): every grid point on the development sets, then a table sorted by
# the pooled log loss of the true object over views 1 … ITERATIONS (pf+planned and pf+random).
#
#   scripts/active_tail_cv.sh OUTDIR [MOP]      (MOP defaults to build/apps/mop/mop)
#
# Environment: SETS (default "examples/mesh-objects/mesh8.json office8"), SEED (5), TRIALS (10),
# ITERATIONS (10), GRID (default: the 19 points of round 16, "NU:SHARE ..."; NU 0 = Gaussian).
# Finished grid points are not rerun. Run from the repository root.
set -euo pipefail
out=${1:?usage: scripts/active_tail_cv.sh OUTDIR [MOP]}
mop=${2:-build/apps/mop/mop}
sets=${SETS:-"examples/mesh-objects/mesh8.json office8"}
seed=${SEED:-5}
trials=${TRIALS:-10}
iterations=${ITERATIONS:-10}
grid=${GRID:-"0:0 0:0.01 0:0.02 0:0.05 3:0 3:0.01 3:0.02 3:0.05 10:0 10:0.01 10:0.02 10:0.05
1.5:0.02 1.5:0.05 3:0.1 1:0.05 1:0.1 1.5:0.1 1:0.02"}
[ -x "$mop" ] || { echo "active_tail_cv.sh: $mop is not an executable mop" >&2; exit 2; }
mkdir -p "$out"
for set in $sets; do
  name=$(basename "$set" .json)
  for point in $grid; do
    nu=${point%%:*}
    share=${point##*:}
    dir="$out/$name-nu$nu-rd$share"
    [ -f "$dir/active.json" ] && continue
    "$mop" --quiet experiment active --world sim --set "$set" --trials "$trials" \
      --iterations "$iterations" --seed "$seed" --conditions pf+planned,pf+random \
      --tail-dof "$nu" --redraw "$share" --json --out "$dir" > /dev/null
  done
done
python3 - "$out" $sets <<'EOF'
import glob, json, os, sys
out, sets = sys.argv[1], [os.path.basename(s)[:-5] if s.endswith('.json') else s for s in sys.argv[2:]]
rows = {}
for s in sets:
    for f in glob.glob(f'{out}/{s}-nu*-rd*/active.json'):
        cfg = os.path.basename(os.path.dirname(f))[len(s) + 1:]
        ll, n, right = [], 0, 0
        for c in json.load(open(f))['conditions']:
            ll += c['log_loss'][1:]
            k = c['calibration']['confident_trials']
            n += k
            right += round(k * c['calibration']['confident_accuracy'])
        rows.setdefault(cfg, {})[s] = (sum(ll) / len(ll), n, right)
print('| ν | share | ' + ' | '.join(f'{s} log loss | {s} confident, right' for s in sets) +
      ' | pooled log loss |')
print('|---|---|' + '---|---|' * len(sets) + '---|')
done = [(c, v) for c, v in rows.items() if len(v) == len(sets)]
for cfg, v in sorted(done, key=lambda cv: sum(x[0] for x in cv[1].values())):
    nu, share = cfg[2:].split('-rd')
    cells = ' | '.join(f'{v[s][0]:.3f} | {v[s][1]}, {v[s][2]}' for s in sets)
    pooled = sum(x[0] for x in v.values()) / len(sets)
    print(f"| {'Gaussian' if float(nu) == 0 else nu} | {share} | {cells} | {pooled:.3f} |")
EOF
