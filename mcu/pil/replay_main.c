/* PIL replay: runs the float controller on every recorded input sample and
 * writes what it computed, so the host can compare it step by step with
 * the double model.
 *   pil_replay INPUT.bin OUTPUT.bin [handwritten|handwritten_guarded|raw]
 * Default is the generated step (typed API); raw is the CasADi entry point
 * wmr_asmc_step itself, unguarded. Each output carries the step's retired
 * instructions, read single-shot from a free-running SysTick (quantised to
 * 40 at icount shift 0, unbiased on average; step_bench gives exact ones). */
#include <stdint.h>
#include <string.h>

#include "cycles.h"
#include "hostio.h"
#include "print.h"
#include "replay_reader.h"
#include "step_under_test.h"

#define OUT_CHUNK 32u /* records per host write */

int app_main(int argc, char *argv[])
{
    static replay_reader_t reader;
    static replay_output_t outputs[OUT_CHUNK];
    if (argc < 3 || replay_open(&reader, argv[1]) != 0) {
        print_str("usage: pil_replay INPUT.bin OUTPUT.bin [handwritten|handwritten_guarded|raw]\n");
        return 64;
    }
    const int out_fd = hostio_open_write(argv[2]);
    if (out_fd < 0) {
        print_str("pil_replay: cannot open output\n");
        return 65;
    }
    cycles_fn_t step = step_generated;
    if (argc > 3 && strcmp(argv[3], "handwritten") == 0) {
        step = step_handwritten;
    } else if (argc > 3 && strcmp(argv[3], "handwritten_guarded") == 0) {
        step = step_handwritten_guarded;
    } else if (argc > 3 && strcmp(argv[3], "raw") == 0) {
        step = step_raw;
    }

    uint32_t n = 0u, faults = 0u, pending = 0u, worst = 0u;
    uint64_t total = 0u;
    cycles_free_run_start();
    const replay_input_t *in;
    while ((in = replay_next(&reader)) != 0) {
        replay_output_t *out = &outputs[pending];
        step_call_t call = {in, reader.parameters, out};
        const uint32_t t0 = cycles_read();
        step(&call);
        const uint32_t t1 = cycles_read();
        out->instructions = cycles_counts_to_insn(cycles_counts_between(t0, t1));
        total += out->instructions;
        worst = out->instructions > worst ? out->instructions : worst;
        faults += out->status != 0;
        n++;
        if (++pending == OUT_CHUNK) {
            if (hostio_write(out_fd, outputs, sizeof outputs) != sizeof outputs) {
                print_str("pil_replay: write failed\n");
                return 66;
            }
            pending = 0u;
        }
    }
    if (pending != 0u &&
        hostio_write(out_fd, outputs, pending * sizeof outputs[0]) != pending * sizeof outputs[0]) {
        print_str("pil_replay: write failed\n");
        return 66;
    }
    hostio_close(out_fd);
    replay_close(&reader);

    print_kv_u32("records", n);
    print_kv_u32("faults", faults);
    print_kv_u32("insn_mean_quantised", n ? (uint32_t)(total / n) : 0u);
    print_kv_u32("insn_max_quantised", worst);
    return n == reader.header.n_records ? 0 : 1;
}
