/* The float build's own sine, cosine and floor (generated/float/wmr_float_math.h)
 * beside libm's sine and cosine, for a test to compare with a double reference.
 *
 * Reads float32 arguments from stdin until its end; writes, for each, five
 * float32 to stdout: wmr_sinf(x), wmr_cosf(x), sinf(x), cosf(x),
 * wmr_floorf(x).  Build with -DWMR_REAL=float and -Igenerated/float. */
#include <math.h>
#include <stdio.h>

#include "wmr_float_math.h"

int main(void)
{
    float x;
    while (fread(&x, sizeof x, 1, stdin) == 1) {
        const float values[5] = {wmr_sinf(x), wmr_cosf(x), sinf(x), cosf(x), wmr_floorf(x)};
        if (fwrite(values, sizeof values[0], 5, stdout) != 5) {
            return 1;
        }
    }
    return ferror(stdin) ? 1 : 0;
}
