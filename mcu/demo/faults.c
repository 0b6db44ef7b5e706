/* Firmware that misbehaves on purpose, to prove the harness never hangs
 * and that a crash is told apart from a verdict.
 *   faults hang   sleep with no timer running: only `timeout` ends it
 *   faults udf    execute an undefined instruction: HardFault, status 90 */
#include <string.h>

#include "cm4.h"

int app_main(int argc, char *argv[])
{
    if (argc > 1 && strcmp(argv[1], "hang") == 0) {
        for (;;) {
            cm4_wfi();
        }
    }
    if (argc > 1 && strcmp(argv[1], "udf") == 0) {
        __asm volatile("udf #0");
    }
    return 3; /* no known mode: still a failure verdict */
}
