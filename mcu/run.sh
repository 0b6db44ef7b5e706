#!/bin/sh
# Run one firmware ELF in QEMU; the exit status is the firmware's verdict
# (via SYS_EXIT_EXTENDED), or 124 if it ran past QEMU_TIMEOUT seconds.
#   usage: run.sh ELF [ARG...]      (ARGs reach app_main's argv[1..])
# Semihosting console goes to stdout (QEMU's default would be stderr).
# -icount shift=S,sleep=off: each instruction advances virtual time by
# 2^S ns and idle time is skipped, so runs and instruction counts are
# repeatable bit for bit. ICOUNT_SHIFT must match the firmware's build;
# ICOUNT_SHIFT=off runs without icount (for an execution trace, which icount's
# instruction budget would cut into blocks that are logged but not run).
# The QEMU machine and core come from the board.env that make writes beside
# the ELF (board/<target>/board.mk); QEMU_EXTRA adds flags (e.g. a trace).
set -eu
elf=${1:?usage: run.sh ELF [ARG...]}
shift
QEMU_MACHINE=mps2-an386 QEMU_CPU=cortex-m4
board="$(dirname "$elf")/board.env"
if [ -f "$board" ]; then
    QEMU_MACHINE=$(sed -n 's/^QEMU_MACHINE=//p' "$board")
    QEMU_CPU=$(sed -n 's/^QEMU_CPU=//p' "$board")
fi
semi="enable=on,target=native,chardev=shc,arg=$(basename "$elf" .elf)"
for a in "$@"; do
    case $a in *,* | *' '*) echo "run.sh: argument may not contain ',' or ' ': $a" >&2; exit 2 ;; esac
    semi="$semi,arg=$a"
done
icount="-icount shift=${ICOUNT_SHIFT:-0},sleep=off"
[ "${ICOUNT_SHIFT:-0}" = off ] && icount=""
exec timeout --kill-after=5 "${QEMU_TIMEOUT:-60}" qemu-system-arm -M "$QEMU_MACHINE" -cpu "$QEMU_CPU" \
    -nographic -monitor none -serial none \
    $icount \
    -chardev stdio,id=shc,mux=off -semihosting-config "$semi" \
    ${QEMU_EXTRA:-} -kernel "$elf"
