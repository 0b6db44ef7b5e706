/* Compare the generated C of every Function with the golden vectors that
 * CasADi computed (generated/wmr_test_vectors.h).
 *
 * Build with -DWMR_REAL=double or -DWMR_REAL=float and the generated/<precision>/
 * sources; exit status 0 when every element meets
 * |c - g| <= tol * max(|g|, 1), tol = WMR_TV_DOUBLE_TOLERANCE or
 * WMR_TV_FLOAT_TOLERANCE.  One line per Function: name, rows, largest error
 * ratio |c - g| / (tol * max(|g|, 1)) (<= 1 passes). */
#include <math.h>
#include <stdio.h>

#include "wmr_test_vectors.h"

#ifndef WMR_REAL
#define WMR_REAL double
#endif
typedef WMR_REAL real;

/* Room for the largest Function (the closed-loop period's nested calls). */
#define CAPACITY 4096
#define POINTERS 256

typedef int (*entry_function)(const real **, real **, int *, real *, int);
typedef int (*work_function)(int *, int *, int *, int *);
typedef const int *(*sparsity_function)(int);
typedef int (*count_function)(void);

#define DECLARE(name)                                                  \
    int name(const real **, real **, int *, real *, int);             \
    int name##_work(int *, int *, int *, int *);                       \
    const int *name##_sparsity_in(int);                                \
    const int *name##_sparsity_out(int);                               \
    int name##_n_in(void);                                             \
    int name##_n_out(void);                                            \
    int name##_casadi_real_size(void);
WMR_TV_FUNCTIONS(DECLARE)

typedef struct {
    const char *name;
    entry_function evaluate;
    work_function work;
    sparsity_function sparsity_in, sparsity_out;
    count_function n_in, n_out, real_size;
    int rows, inputs, outputs, width_in, width_out;
    const int *sizes_in, *sizes_out;
    const double *golden_in, *golden_out;
} test_case;

#define CASE(name)                                                                        \
    {#name, name, name##_work, name##_sparsity_in, name##_sparsity_out, name##_n_in,      \
     name##_n_out, name##_casadi_real_size, WMR_TV_##name##_ROWS, WMR_TV_##name##_N_IN,   \
     WMR_TV_##name##_N_OUT, WMR_TV_##name##_WIDTH_IN, WMR_TV_##name##_WIDTH_OUT,          \
     wmr_tv_##name##_sizes_in, wmr_tv_##name##_sizes_out, &wmr_tv_##name##_in[0][0],      \
     &wmr_tv_##name##_out[0][0]},
static const test_case cases[] = {WMR_TV_FUNCTIONS(CASE)};

/* Dense column vector of the expected length. */
static int dense_column(const int *sparsity, int size)
{
    return sparsity[0] == size && sparsity[1] == 1 && sparsity[2] == 1;
}

static int check(const test_case *c, double tolerance)
{
    static real inputs[CAPACITY], outputs[CAPACITY], w[CAPACITY];
    static int iw[CAPACITY];
    static const real *arg[POINTERS];
    static real *res[POINTERS];
    int sz_arg, sz_res, sz_iw, sz_w, row, i, offset, failures = 0;
    double worst = 0;
    if (c->real_size() != (int)sizeof(real) || c->n_in() != c->inputs || c->n_out() != c->outputs) {
        printf("%s FAIL: signature or precision differs from the vectors\n", c->name);
        return 1;
    }
    c->work(&sz_arg, &sz_res, &sz_iw, &sz_w);
    if (sz_arg > POINTERS || sz_res > POINTERS || sz_iw > CAPACITY || sz_w > CAPACITY ||
        c->width_in > CAPACITY || c->width_out > CAPACITY) {
        printf("%s FAIL: work sizes exceed the test's buffers\n", c->name);
        return 1;
    }
    for (i = 0; i < c->inputs; ++i) {
        if (!dense_column(c->sparsity_in(i), c->sizes_in[i])) {
            printf("%s FAIL: input %d is not a dense column of %d\n", c->name, i, c->sizes_in[i]);
            return 1;
        }
    }
    for (i = 0; i < c->outputs; ++i) {
        if (!dense_column(c->sparsity_out(i), c->sizes_out[i])) {
            printf("%s FAIL: output %d is not a dense column of %d\n", c->name, i, c->sizes_out[i]);
            return 1;
        }
    }
    for (row = 0; row < c->rows; ++row) {
        for (i = 0; i < c->width_in; ++i) {
            inputs[i] = (real)c->golden_in[row * c->width_in + i];
        }
        for (i = 0, offset = 0; i < c->inputs; offset += c->sizes_in[i], ++i) {
            arg[i] = inputs + offset;
        }
        for (i = 0, offset = 0; i < c->outputs; offset += c->sizes_out[i], ++i) {
            res[i] = outputs + offset;
        }
        if (c->evaluate(arg, res, iw, w, 0) != 0) {
            printf("%s FAIL: row %d returned an error\n", c->name, row);
            return 1;
        }
        for (i = 0; i < c->width_out; ++i) {
            double golden = c->golden_out[row * c->width_out + i];
            double scale = fabs(golden) > 1 ? fabs(golden) : 1;
            double ratio = fabs((double)outputs[i] - golden) / (tolerance * scale);
            if (!(ratio <= 1)) {
                if (failures < 5) {
                    printf("%s FAIL: row %d element %d: C %.17g, CasADi %.17g\n", c->name, row, i,
                           (double)outputs[i], golden);
                }
                ++failures;
            }
            if (ratio > worst || ratio != ratio) {
                worst = ratio;
            }
        }
    }
    printf("%s rows %d worst_ratio %.3g\n", c->name, c->rows, worst);
    return failures != 0;
}

int main(void)
{
    const double tolerance = sizeof(real) == sizeof(float) ? WMR_TV_FLOAT_TOLERANCE
                                                           : WMR_TV_DOUBLE_TOLERANCE;
    unsigned index;
    int failed = 0;
    for (index = 0; index < sizeof cases / sizeof cases[0]; ++index) {
        failed += check(&cases[index], tolerance);
    }
    printf("%s: %d of %u functions failed (tolerance %g)\n", failed ? "FAIL" : "PASS", failed,
           (unsigned)(sizeof cases / sizeof cases[0]), tolerance);
    return failed ? 1 : 0;
}
