#!/usr/bin/env bash
# The threaded tests under ThreadSanitizer (preset `tsan`): the Runner (worker thread, result
# pool, mailbox) and the SessionWriter (writer thread, bounded queue), plus everything else in
# those two binaries that runs quickly. A data race fails the run (halt_on_error).
#   scripts/tsan_tests.sh [gtest filter]
set -euo pipefail
cd "$(dirname "$0")/.."
filter=${1:-'Runner*:RunnerPool*:SessionWriter*:SelfContainedSession*:SessionFrameSource*:FramePipeline*'}
cmake --preset tsan >/dev/null
cmake --build --preset tsan -j "$(nproc)" --target reachlab_pipeline_tests reachlab_sessions_tests
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tests/tsan.supp ${TSAN_OPTIONS:-}"
for suite in pipeline sessions; do
  echo "tsan_tests: reachlab_${suite}_tests --gtest_filter=$filter"
  "build/tsan/tests/reachlab_${suite}_tests" --gtest_filter="$filter" --gtest_brief=1
done
