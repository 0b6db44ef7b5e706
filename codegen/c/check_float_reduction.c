/* Every float's reduced argument (generated/float/wmr_float_math.h), for a
 * test to hold against the bound the analyser's copy clamps to.
 *
 *     check_float_reduction FIRST LAST
 *
 * evaluates wmr_float_reduce on each float whose bit pattern lies in
 * [FIRST, LAST] (decimal, 0 .. 4294967295) and prints one line: the count,
 * the largest |r| (%a) and the first bit pattern that reaches it.  Build
 * with -DWMR_REAL=float and -Igenerated/float. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wmr_float_math.h"

int main(int argc, char **argv)
{
    uint64_t first, last, bits, count = 0;
    uint32_t widest = 0;
    float largest = -1.0f;
    if (argc != 3) {
        fprintf(stderr, "usage: %s FIRST LAST\n", argv[0]);
        return 2;
    }
    first = strtoull(argv[1], NULL, 10);
    last = strtoull(argv[2], NULL, 10);
    if (first > last || last > UINT32_MAX) {
        fprintf(stderr, "%s: need FIRST <= LAST <= 4294967295\n", argv[0]);
        return 2;
    }
    for (bits = first; bits <= last; ++bits) {
        const uint32_t pattern = (uint32_t)bits;
        float x, reduced;
        memcpy(&x, &pattern, sizeof x);
        (void)wmr_float_reduce(x, &reduced);
        if (!(fabsf(reduced) <= largest)) {     /* a NaN r counts as the widest */
            largest = isnan(reduced) ? INFINITY : fabsf(reduced);
            widest = pattern;
        }
        ++count;
    }
    printf("%llu %a %lu\n", (unsigned long long)count, (double)largest, (unsigned long)widest);
    return 0;
}
