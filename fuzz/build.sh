#!/usr/bin/env bash
# Build the libFuzzer target on the typed controller API of every kind, one
# binary per precision, into build/fuzz/ (clang with libFuzzer, ASan and UBSan;
# on Debian the runtimes come with libclang-rt-14-dev).  Every generated source
# of the precision goes in: the kinds table wmr_kinds.c names each kind's API
# and Functions, so a new kind needs no edit here.
#   usage: [WMR_FUZZ_PRECISIONS="double float"] fuzz/build.sh [OUTDIR [EXTRA_CFLAGS...]]
#          -> OUTDIR/fuzz_controller_<precision> for each precision listed
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/fuzz}
shift || true
mkdir -p "$out"
built=()
compilers=()
# One clang per precision, side by side (one core each); any failure fails the build.
for precision in ${WMR_FUZZ_PRECISIONS:-double float}; do
  case $precision in
    double|float) ;;
    *) echo "fuzz/build.sh: WMR_FUZZ_PRECISIONS: $precision is not double or float" >&2; exit 2 ;;
  esac
  dir=generated/$precision
  clang -std=c99 -Wall -Wextra -Werror -g -O1 \
    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all "$@" \
    -DWMR_REAL=$precision -I"$dir" fuzz/fuzz_controller.c \
    "$dir"/wmr_*.c -lm -o "$out/fuzz_controller_$precision" &
  compilers+=($!)
  built+=("$out/fuzz_controller_$precision")
done
status=0
for compiler in "${compilers[@]}"; do
  wait "$compiler" || status=$?
done
[ "$status" -eq 0 ] || exit "$status"
echo "${built[*]}"
