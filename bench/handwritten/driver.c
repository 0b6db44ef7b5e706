/* Callgrind driver: run the generated or the hand-written ASMC step over the
 * golden rows of wmr_asmc_step (generated/wmr_test_vectors.h), `repeat` times.
 *
 *   driver generated|handwritten REPEAT
 *
 * First checks both against the golden outputs (so the comparison is of two
 * correct steps), then times only the chosen one; callgrind counts
 * instructions with --toggle-collect on the step function. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "asmc_step.h"
#include "wmr_asmc_step.h"
#include "wmr_test_vectors.h"

#define ROWS WMR_TV_wmr_asmc_step_ROWS
#define WIDTH_IN WMR_TV_wmr_asmc_step_WIDTH_IN
#define WIDTH_OUT WMR_TV_wmr_asmc_step_WIDTH_OUT

static real inputs[ROWS][WIDTH_IN];

static void generated(const real *in, real *out)
{
    const real *arg[wmr_asmc_step_SZ_ARG];
    real *res[wmr_asmc_step_SZ_RES];
    int iw[wmr_asmc_step_SZ_IW + 1];
    real w[wmr_asmc_step_SZ_W + 1];
    arg[0] = in; arg[1] = in + 3; arg[2] = in + 5; arg[3] = in + 12; arg[4] = in + 16;
    res[0] = out; res[1] = out + 2; res[2] = out + 4; res[3] = out + 8; res[4] = out + 10;
    res[5] = out + 12; res[6] = out + 15;
    wmr_asmc_step(arg, res, iw, w, 0);
}

static void handwritten(const real *in, real *out)
{
    handwritten_asmc_step(in, in + 3, in + 5, in + 12, in + 16, out, out + 2, out + 4, out + 8,
                          out + 10, out + 12, out + 15);
}

int main(int argc, char **argv)
{
    void (*chosen)(const real *, real *);
    real out[WIDTH_OUT];
    double worst[2] = {0, 0}, checksum = 0;
    long repeat, r;
    int row, i, which;
    if (argc != 3 || (strcmp(argv[1], "generated") != 0 && strcmp(argv[1], "handwritten") != 0)) {
        fprintf(stderr, "usage: driver generated|handwritten REPEAT\n");
        return 2;
    }
    chosen = strcmp(argv[1], "generated") == 0 ? generated : handwritten;
    repeat = atol(argv[2]);
    for (row = 0; row < ROWS; ++row)
        for (i = 0; i < WIDTH_IN; ++i)
            inputs[row][i] = (real)wmr_tv_wmr_asmc_step_in[row][i];
    for (which = 0; which < 2; ++which) {
        for (row = 0; row < ROWS; ++row) {
            (which == 0 ? generated : handwritten)(inputs[row], out);
            for (i = 0; i < WIDTH_OUT; ++i) {
                double golden = wmr_tv_wmr_asmc_step_out[row][i];
                double error = fabs((double)out[i] - golden) / (fabs(golden) > 1 ? fabs(golden) : 1);
                if (error > worst[which]) worst[which] = error;
            }
        }
    }
    for (r = 0; r < repeat; ++r) {
        for (row = 0; row < ROWS; ++row) {
            chosen(inputs[row], out);
            checksum += (double)out[1];
        }
    }
    printf("calls %ld worst_error_generated %.3g worst_error_handwritten %.3g checksum %.6g\n",
           repeat * ROWS, worst[0], worst[1], checksum);
    return 0;
}
