/* Instructions per controller sample, generated vs hand-written, on the
 * inputs of a recorded closed-loop run (so branch mix is the real one).
 *   step_bench INPUT.bin [STRIDE]   measure every STRIDE-th record
 * Each record is measured exactly: cycles_measure_milli with 40 repetitions
 * of the same (pure) call spans whole SysTick counts. */
#include <stdint.h>
#include <stdlib.h>

#include "cycles.h"
#include "print.h"
#include "replay_reader.h"
#include "step_under_test.h"

#define REPS 40u /* one SysTick count = 40 instructions at icount shift 0 */

typedef struct {
    uint64_t sum_milli;
    uint32_t max_milli;
    uint32_t min_milli;
} tally_t;

static void tally_add(tally_t *t, uint32_t milli)
{
    t->sum_milli += milli;
    t->max_milli = milli > t->max_milli ? milli : t->max_milli;
    t->min_milli = milli < t->min_milli ? milli : t->min_milli;
}

static void tally_print(const char *name, const tally_t *t, uint32_t n)
{
    print_str(name);
    print_str("_insn_mean=");
    print_u32((uint32_t)((t->sum_milli / n + 500u) / 1000u));
    print_str(" max=");
    print_u32((t->max_milli + 500u) / 1000u);
    print_str(" min=");
    print_u32((t->min_milli + 500u) / 1000u);
    print_str("\n");
}

int app_main(int argc, char *argv[])
{
    static replay_reader_t reader;
    if (argc < 2 || replay_open(&reader, argv[1]) != 0) {
        print_str("usage: step_bench INPUT.bin [STRIDE]\n");
        return 64;
    }
    const uint32_t stride = argc > 2 ? (uint32_t)atoi(argv[2]) : 1u;
    tally_t gen = {0u, 0u, UINT32_MAX}, raw = {0u, 0u, UINT32_MAX}, guard = {0u, 0u, UINT32_MAX}, hw = {0u, 0u, UINT32_MAX};
    tally_t hw_guarded = {0u, 0u, UINT32_MAX}, fast_guard = {0u, 0u, UINT32_MAX};
    tally_t hw_guard = {0u, 0u, UINT32_MAX};
    uint32_t measured = 0u, status_mismatches = 0u, faults = 0u;
    replay_output_t out;
    const replay_input_t *in;
    for (uint32_t k = 0; (in = replay_next(&reader)) != 0; ++k) {
        if (stride == 0u || k % stride != 0u) {
            continue;
        }
        step_call_t call = {in, reader.parameters, &out};
        step_typed_prepare(reader.parameters, &in->state[2]);
        const uint32_t g = cycles_measure_milli(step_typed_core, &call, REPS);
        const int typed_status = step_typed_status();
        const uint32_t hg = cycles_measure_milli(step_handwritten_guarded_core, &call, REPS);
        /* Like for like only if both guards take the same decision. */
        status_mismatches += typed_status != step_handwritten_guarded_status();
        faults += typed_status != 0;
        const uint32_t f = cycles_measure_milli(step_typed_fast_guard_only, &call, REPS);
        const uint32_t hq = cycles_measure_milli(step_handwritten_guard_only, &call, REPS);
        const uint32_t r = cycles_measure_milli(step_raw, &call, REPS);
        const uint32_t h = cycles_measure_milli(step_handwritten, &call, REPS);
        const uint32_t q = cycles_measure_milli(step_guard_only, &call, REPS);
        if (g == UINT32_MAX || r == UINT32_MAX || h == UINT32_MAX || q == UINT32_MAX
                || hg == UINT32_MAX || f == UINT32_MAX || hq == UINT32_MAX) {
            print_str("measurement wrapped\n");
            return 1;
        }
        tally_add(&gen, g);
        tally_add(&raw, r);
        tally_add(&guard, q);
        tally_add(&hw, h);
        tally_add(&hw_guarded, hg);
        tally_add(&fast_guard, f);
        tally_add(&hw_guard, hq);
        measured++;
    }
    replay_close(&reader);
    if (measured == 0u) {
        print_str("no records\n");
        return 1;
    }
    print_kv_u32("records_measured", measured);
    tally_print("typed", &gen, measured);
    tally_print("raw", &raw, measured);
    tally_print("handwritten", &hw, measured);
    tally_print("guard", &guard, measured);
    tally_print("handwritten_guarded", &hw_guarded, measured);
    tally_print("typed_fast_guard", &fast_guard, measured);
    tally_print("handwritten_guard", &hw_guard, measured);
    print_kv_u32("status_mismatches", status_mismatches);
    print_kv_u32("faults", faults);
    /* Mean ratios in per mille, the figures the <= 1.1x target is about. */
    print_kv_u32("typed_vs_handwritten_permille", (uint32_t)(gen.sum_milli * 1000u / hw.sum_milli));
    print_kv_u32("typed_vs_handwritten_guarded_permille",
                 (uint32_t)(gen.sum_milli * 1000u / hw_guarded.sum_milli));
    print_kv_u32("raw_vs_handwritten_permille", (uint32_t)(raw.sum_milli * 1000u / hw.sum_milli));
    return 0;
}
