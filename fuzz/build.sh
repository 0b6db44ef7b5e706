#!/usr/bin/env bash
# Build the libFuzzer target on the typed controller API, one binary per
# precision, into build/fuzz/ (clang with libFuzzer, ASan and UBSan; on Debian
# the runtimes come with libclang-rt-14-dev).
#   usage: fuzz/build.sh [OUTDIR [EXTRA_CFLAGS...]]
#          -> OUTDIR/fuzz_controller_{double,float}
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/fuzz}
shift || true
mkdir -p "$out"
for precision in double float; do
  dir=generated/$precision
  clang -std=c99 -Wall -Wextra -Werror -g -O1 \
    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all "$@" \
    -DWMR_REAL=$precision -I"$dir" fuzz/fuzz_controller.c \
    "$dir"/wmr_asmc_controller.c "$dir"/wmr_smc_controller.c "$dir"/wmr_controller.c \
    "$dir"/wmr_asmc_step.c "$dir"/wmr_smc_step.c -lm -o "$out/fuzz_controller_$precision"
done
echo "$out/fuzz_controller_double $out/fuzz_controller_float"
