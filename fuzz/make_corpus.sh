#!/usr/bin/env bash
# Seed corpora for the fuzz targets beyond the small committed fuzz/seeds: the real recordings
# of ../shared/data and files written by a built `mop` (small runs of every command whose
# output another command reads). Not committed (large); fuzz/run.sh --corpus DIR uses them.
#
#   fuzz/make_corpus.sh MOP OUT     e.g. fuzz/make_corpus.sh build/apps/mop/mop /tmp/corpus
set -euo pipefail
mop=$(realpath "$1")
out=$(realpath -m "$2")
here=$(cd "$(dirname "$0")" && pwd)
data=$here/../../shared/data
bundle() { python3 "$here/bundle.py" "$@"; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"/{pcd,kinect,calibration,dataset,washington,object_set,feature_file,model,object_memory,report}

if [ -d "$data" ]; then
  cp "$data"/pcl-scenes/*.pcd "$out/pcd/"
  cp "$data"/mosd/learn/learn0.pcd "$data"/mosd/learn/learn33.pcd "$out/pcd/" 2>/dev/null || true
  for x in "$data"/kinect-frames/*.xml; do
    s=${x%.xml}
    bundle "$out/kinect/$(basename "$s").bundle" --as frame_depth.tiff="${s}_depth.tiff" \
      frame_rgb.tiff="${s}_rgb.tiff" frame.xml="$x"
  done
fi

# A small turntable dataset, its features and a model.
"$mop" -q synth turntable --preset mpi-ipa --instances 1 --views 2 --scale 0.2 --seed 2 \
  --out "$work/tt" --dump-set "$work/set/set.json"
(cd "$work/tt" && bundle "$out/dataset/turntable.bundle" . dataset.json \
  $(find . -path '*view_0000*' -type f | sed 's|^\./||' | sort | head -12))
bundle "$out/object_set/mpi-ipa.bundle" "$work/set"
"$mop" -q features "$work/tt" --out "$work/tt.mopfeat"
cp "$work/tt.mopfeat" "$out/feature_file/"
"$mop" -q train "$work/tt.mopfeat" --quick --words 4 --out "$work/tt.mopmodel"
cp "$work/tt.mopmodel" "$out/model/"

# Object memories (both forms) and chapter-3 experiment outputs for mop report.
"$mop" -q active learn --world box --objects 3 --views 10 --out "$out/object_memory/box3.json"
"$mop" -q active learn --world box --objects 3 --views 10 --memory "$out/object_memory/box3.sqlite"
"$mop" -q experiment active --world box --objects 3 --trials 1 --iterations 2 --views 10 \
  --out "$work/exp"
"$mop" -q experiment rotation --world box --objects 3 --trials 1 --iterations 2 --views 10 \
  --offsets 0 15 --out "$work/exp"
(cd "$work/exp" && bundle "$out/report/active_rotation.bundle" . $(ls *.json *.csv 2>/dev/null))
echo "corpus in $out:"
for d in "$out"/*; do echo "  $(basename "$d"): $(ls "$d" | wc -l) files, $(du -sh "$d" | cut -f1)"; done
