/* Deliberately wrong firmware: double arithmetic and double libm. It exists
 * so a test can prove check_no_double.sh rejects such a build; never ship. */
#include <math.h>

#include "print.h"

static volatile double s_input = 0.5; /* volatile: keep the work at run time */

int app_main(int argc, char *argv[])
{
    (void)argc;
    (void)argv;
    const double x = s_input;
    const double y = sin(x) * 3.0 + sqrt(x) / (x + 1.0) + atan2(x, 2.0);
    print_kv_f32("y", (float)y);
    return 0;
}
