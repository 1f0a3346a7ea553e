#!/usr/bin/env bash
# Crash test of a real recording process: `reachlab-cli synth --out` (full pipeline, 640x480,
# paced at 30 fps like a camera) killed with SIGKILL at random moments, N times. Each killed
# file must open and validate (`reachlab-cli info`); the script prints how many frames it holds
# against how many the process had been given (elapsed time x fps), i.e. the data lost.
#
#   scripts/session_kill_loop.sh build/release/app/reachlab-cli [N=10] [images=jpeg] [dir]
set -u
CLI=${1:?usage: $0 path/to/reachlab-cli [kills] [images] [dir]}
N=${2:-10}
IMAGES=${3:-jpeg}
DIR=${4:-/tmp/reachlab_kill_loop}
mkdir -p "$DIR"
opened=0
failed=0
worst_lost=0
printf "%4s %8s %8s %8s %9s  %s\n" kill after_s frames given lost_s result
for i in $(seq 1 "$N"); do
  f="$DIR/kill_$i.h5"
  rm -f "$f"
  "$CLI" synth --motion imaginary-box --seconds 120 --loop --real-time --images "$IMAGES" \
    --resolution 640x480 --out "$f" >/dev/null 2>"$DIR/kill_$i.err" &
  pid=$!
  while [ ! -s "$f" ]; do sleep 0.01; done  # the writer created the file: frames start now
  t0=$(date +%s.%N)
  delay=$(awk -v s="$RANDOM" 'BEGIN { srand(s); printf "%.3f", 1.0 + 7.0 * rand() }')
  sleep "$delay"
  kill -9 "$pid"
  wait "$pid" 2>/dev/null
  t1=$(date +%s.%N)
  if out=$("$CLI" --json info "$f" 2>&1); then
    frames=$(printf "%s" "$out" | /usr/bin/python3 -c "import json,sys; print(json.load(sys.stdin)['frames'])")
    given=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%d", (b - a) * 30 }')
    lost=$(awk -v g="$given" -v f="$frames" 'BEGIN { printf "%.2f", (g - f) / 30 }')
    worst_lost=$(awk -v w="$worst_lost" -v l="$lost" 'BEGIN { print (l > w ? l : w) }')
    opened=$((opened + 1))
    printf "%4d %8.2f %8d %8d %9s  opens\n" "$i" "$delay" "$frames" "$given" "$lost"
  else
    failed=$((failed + 1))
    printf "%4d %8.2f %8s %8s %9s  FAILS: %s\n" "$i" "$delay" - - - "$(printf "%s" "$out" | tail -1)"
  fi
done
echo "kills $N: $opened files open, $failed fail; worst data lost ${worst_lost} s (given = elapsed since the file appeared x 30 fps, an upper bound)"
[ "$failed" -eq 0 ]
