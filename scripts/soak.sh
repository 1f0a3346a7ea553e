#!/usr/bin/env bash
# Soak test of a real-time recording: `reachlab-cli synth --out` (full pipeline, 640x480, paced
# at 30 fps like a camera, looping imaginary-box, JPEG images) for SECONDS. Samples the
# recorder's resident memory every INTERVAL s and prints it, then the recording's counters: the
# memory must stay flat after warm-up and no frame or image may be dropped. With a scene the
# pipeline also checks collisions and tags every wrist sample into the reach clouds (which keep
# every sample by design: ~38 MB per hour at 30 fps).
#
#   scripts/soak.sh build/release/app/reachlab-cli [seconds=3600] [images=jpeg] [dir=/tmp/reachlab_soak] [scene]
set -euo pipefail
CLI=${1:?usage: $0 path/to/reachlab-cli [seconds] [images] [dir]}
SECONDS_TOTAL=${2:-3600}
IMAGES=${3:-jpeg}
DIR=${4:-/tmp/reachlab_soak}
SCENE=${5:-}
scene_args=()
[[ -n "$SCENE" ]] && scene_args=(--scene "$SCENE")
INTERVAL=60
mkdir -p "$DIR"
out="$DIR/soak.h5"
rm -f "$out"
"$CLI" --json synth --motion imaginary-box --seconds "$SECONDS_TOTAL" --loop --real-time --images "$IMAGES" \
  --resolution 640x480 "${scene_args[@]}" --out "$out" >"$DIR/soak.json" 2>"$DIR/soak.err" &
pid=$!
start=$(date +%s)
printf "%8s %10s %10s\n" elapsed_s rss_kib file_mib
while kill -0 "$pid" 2>/dev/null; do
  rss=$(awk '/VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null || echo 0)
  size=$(du -m "$out" 2>/dev/null | cut -f1 || echo 0)
  printf "%8d %10s %10s\n" $(($(date +%s) - start)) "${rss:-0}" "${size:-0}"
  for _ in $(seq 1 "$INTERVAL"); do kill -0 "$pid" 2>/dev/null || break; sleep 1; done
done
wait "$pid"
status=$?
echo "exit $status"
cat "$DIR/soak.json"
"$CLI" --json info "$out" | /usr/bin/python3 -c '
import json, sys
j = json.load(sys.stdin)
r = j["recording"]
print("frames %d over %.1f s; frames dropped %d, images dropped %d, state %s" % (
    j["frames"], j["duration_s"], r["frames_dropped"], r["images_dropped"], r["state"]))
sys.exit(0 if r["frames_dropped"] == 0 and r["images_dropped"] == 0 else 1)'
