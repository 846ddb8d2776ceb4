#!/usr/bin/env bash
# Builds fuzz targets with clang's libFuzzer (cmake -DMOP_FUZZ=ON) and runs each for a bounded
# time on its seeds (fuzz/seeds/<target> and fuzz/regressions/<target>, plus what
# fuzz/make_corpus.sh put into CORPUS/<target>, when present). New crashing inputs land in
# OUT/<target>/crash-*; the script fails when there is one.
#
#   fuzz/run.sh [--build DIR] [--no-build] [--seconds N] [--corpus DIR] [--out DIR] [TARGET...]
#
# Default: build-fuzz-ci, 20 s, the readers of mop::io (pcd kinect calibration dataset
# washington: CI's share, a small clang build). docs/reliability.md has the long runs.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-fuzz-ci seconds=20 corpus="" out="" no_build=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --no-build) no_build=1; shift ;;
    --seconds) seconds=$2; shift 2 ;;
    --corpus) corpus=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(pcd kinect calibration dataset washington)
out=${out:-$build/fuzz-out}
if [ $no_build = 1 ]; then
  :
elif [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
    -DCMAKE_CXX_COMPILER=clang++ -DMOP_FUZZ=ON -DMOP_BUILD_TESTS=OFF -DMOP_BUILD_BENCH=OFF \
    -DMOP_BUILD_EXAMPLES=OFF >/dev/null
fi
[ $no_build = 1 ] || cmake --build "$build" -j "$(nproc)" --target "${targets[@]/#/fuzz_}"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/fuzz/lsan.supp}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export OPENCV_LOG_LEVEL=ERROR
status=0
for t in "${targets[@]}"; do
  work=$out/$t
  mkdir -p "$work/corpus"
  dirs=("$work/corpus" fuzz/seeds/$t)
  [ -d fuzz/regressions/$t ] && dirs+=(fuzz/regressions/$t)
  [ -n "$corpus" ] && [ -d "$corpus/$t" ] && dirs+=("$corpus/$t")
  dict=()
  [ -f fuzz/dict/$t.dict ] && dict=(-dict=fuzz/dict/$t.dict)
  echo "fuzz_$t: ${seconds} s"
  if ! "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=25 -rss_limit_mb=2048 \
      -max_len=65536 -artifact_prefix="$work/" -print_final_stats=1 "${dict[@]}" "${dirs[@]}" \
      >"$work/log.txt" 2>&1; then
    echo "fuzz_$t: FAILED (see $work/log.txt, inputs $work/crash-* / leak-* / timeout-*)"
    tail -40 "$work/log.txt"
    status=1
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|cov: " "$work/log.txt" | tail -3 || true
done
exit $status
