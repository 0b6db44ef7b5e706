#!/usr/bin/env bash
# Long libFuzzer run on the typed controller API, both precisions (the test
# suite runs the same target for a few seconds).  The corpus is kept in
# build/fuzz/corpus_<precision> so later runs continue where this one stopped.
#   usage: bench/fuzz_long.sh [SECONDS_PER_PRECISION]   (default 600)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
bash fuzz/build.sh build/fuzz >/dev/null
for precision in double float; do
  corpus=build/fuzz/corpus_$precision
  mkdir -p "$corpus"
  echo "== fuzz_controller_$precision for ${seconds} s"
  build/fuzz/fuzz_controller_$precision -max_total_time="$seconds" -print_final_stats=1 \
    -artifact_prefix=build/fuzz/ "$corpus" 2>&1 \
    | grep -E "^(stat::|Done|==[0-9]+==ERROR|SUMMARY)" || true
  if ls build/fuzz/crash-* >/dev/null 2>&1; then
    echo "crash inputs in build/fuzz/crash-*"; exit 1
  fi
done
