/* One Function's values for a test to compare two prints of its C
 * (codegen/straight_line.py against CasADi's own statements).
 *
 * Build with -DWMR_REAL=double or float, -DFUNCTION=<name>, -DINPUTS=<n>
 * and -DOUTPUTS=<m> (the Function: one dense input of n elements, one
 * dense output of m) beside the Function's source.  Reads n WMR_REAL at a
 * time from stdin until its end; writes m WMR_REAL for each. */
#include <stdio.h>

typedef WMR_REAL real;

int FUNCTION(const real **arg, real **res, int *iw, real *w, int mem);

int main(void)
{
    real input[INPUTS], output[OUTPUTS], work[1];
    int integer_work[1];
    const real *arg[1];
    real *res[1];
    arg[0] = input;
    res[0] = output;
    while (fread(input, sizeof input[0], INPUTS, stdin) == INPUTS) {
        if (FUNCTION(arg, res, integer_work, work, 0) != 0
                || fwrite(output, sizeof output[0], OUTPUTS, stdout) != OUTPUTS) {
            return 1;
        }
    }
    return ferror(stdin) ? 1 : 0;
}
