#!/bin/sh
# Resource report for each firmware ELF: flash, RAM, stack (static call-graph
# bound and painted high-water from a QEMU run), and the no-double / no-heap
# checks. Exit status is nonzero if any check fails.
# usage: report.sh build/NAME.elf...   (run from mcu/, after make)
set -u
BUILD=${BUILD:-build}
status=0

section() { arm-none-eabi-size -A "$1" | awk -v s="$2" '$1 == s { print $2; f = 1 } END { if (!f) print 0 }'; }

for elf in "$@"; do
    name=$(basename "$elf" .elf)
    echo "== $name"
    text=$(section "$elf" .text); exidx=$(section "$elf" .ARM.exidx)
    data=$(section "$elf" .data); bss=$(section "$elf" .bss); stack=$(section "$elf" .stack)
    echo "flash_bytes=$((text + exidx + data))   (.text $text, .ARM.exidx $exidx, .data init $data)"
    echo "ram_static_bytes=$((data + bss))   (.data $data, .bss $bss; no heap)"
    echo "stack_reserved_bytes=$stack"

    # Function-pointer targets per application: the call graph cannot see them.
    case $name in
        pi_demo) indirect="--indirect plant_sense --indirect plant_advance" ;;
        cycles_test) indirect="--indirect nops_1000 --indirect loop_500 --indirect empty_call" ;;
        pil_closed_loop) indirect="--indirect sense --indirect advance" ;;
        pil_replay | step_bench) indirect="--indirect step_generated --indirect step_handwritten --indirect step_raw --indirect step_typed_core --indirect empty_call" ;;
        *) indirect=$(sed -n 's/^indirect: *//p' "$BUILD/$name.indirect" 2>/dev/null | sed 's/\([^ ]*\)/--indirect \1/g') ;;
    esac
    ci=$(sed -n 's/^LOAD \(.*\.o\)$/\1/p' "$BUILD/$name.map" | sed 's/\.o$/.ci/')
    # shellcheck disable=SC2086
    python3 ./stack_graph.py --root reset_c --isr SysTick_Handler --isr HardFault_Handler $indirect $ci

    # Firmware that needs input files reports its stack only on a real run
    # (mcu_report.py does those); here it runs with no arguments.
    out=$(./run.sh "$elf" 2>&1)
    rc=$?
    painted=$(printf '%s\n' "$out" | sed -n 's/^stack_used_bytes=//p' | tail -1)
    echo "stack_painted_high_water_bytes=${painted:-not printed by firmware} (run exit status $rc)"

    NM=arm-none-eabi-nm ./check_no_double.sh "$elf" || status=1
    heap=$(arm-none-eabi-nm "$elf" | awk '{ print $NF }' | grep -E '^(malloc|free|calloc|realloc|_malloc_r|_free_r|_sbrk|_sbrk_r)$' || true)
    if [ -n "$heap" ]; then
        echo "check_no_heap: FAIL: $(echo $heap)"
        status=1
    else
        echo "check_no_heap: OK"
    fi
done
exit $status
