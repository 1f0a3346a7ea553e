#!/usr/bin/env bash
# Builds the libFuzzer targets (preset `fuzz`, clang) and runs each for a short time on small
# seeds: a crash, sanitizer report, hang (30 s on one input: a slow CI machine under ASan must not
# fail on a valid input) or memory blow-up fails the script (CI runs it).
#   scripts/fuzz_smoke.sh [seconds per target = 20]
# Seeds: a session recorded by the release build's reachlab-cli, the test BVH clips, a scene and
# a calibration; longer runs and their numbers: docs/fuzzing.md.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
cli=build/release/app/reachlab-cli
[[ -x $cli ]] || { echo "fuzz_smoke: build the release preset first ($cli)" >&2; exit 1; }
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"
work=$(mktemp -d /tmp/reachlab_fuzz_smoke.XXXXXX)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work"/seeds/{session_reader,bvh,scene,calibration}
"$cli" synth --motion imaginary-box --seconds 0.3 --resolution 64x48 --images png \
  --scene workbench --out "$work/seeds/session_reader/s.h5" >/dev/null
"$cli" synth --motion imaginary-box --seconds 0.1 --resolution 64x48 --out "$work/rig" >/dev/null
cp "$work/rig/rig_calibration.yml" "$work/seeds/calibration/"
head -c 20000 ../shared/data/bvh/cmu_115_02.bvh > "$work/seeds/bvh/head.bvh" 2>/dev/null ||
  printf 'HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n}\nMOTION\nFrames: 1\nFrame Time: 0.03\n0 0 0\n' \
    > "$work/seeds/bvh/tiny.bvh"
printf '{"reachlab_scene": 1, "name": "s", "obstacles": [{"name": "b", "type": "box", "position": [0.5, 0, 1], "size": [0.2, 0.2, 0.2]}]}' \
    > "$work/seeds/scene/box.json"
for target in session_reader bvh scene calibration; do
  mkdir -p "$work/corpus/$target"
  echo "fuzz_smoke: fuzz_$target for $seconds s"
  ASAN_OPTIONS=detect_leaks=0 build/fuzz/tests/fuzz/fuzz_$target -max_total_time="$seconds" -timeout=30 \
    -rss_limit_mb=2048 -max_len=300000 -print_final_stats=1 "$work/corpus/$target" "$work/seeds/$target" \
    2>"$work/$target.log" || { tail -60 "$work/$target.log" >&2; exit 1; }
  grep -E "stat::number_of_executed_units|cov:" "$work/$target.log" | tail -2
done
echo "fuzz_smoke: 4 passed, 0 failed"
