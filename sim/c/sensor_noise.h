/* Seeded additive sensor noise of the C simulator (sim/c/run.c): single runs
 * and the batch mode draw the same numbers for the same seed, so a campaign
 * run and its replay agree. */
#ifndef WMR_SENSOR_NOISE_H
#define WMR_SENSOR_NOISE_H

#include <math.h>
#include <stdint.h>

/* splitmix64: small, fast, seeded; enough for additive sensor noise. */
static uint64_t next_random(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double standard_normal(uint64_t *state)
{
    /* Box-Muller; u1 in (0, 1] so the log is finite. */
    double u1 = ((double)(next_random(state) >> 11) + 1.0) * (1.0 / 9007199254740992.0);
    double u2 = (double)(next_random(state) >> 11) * (1.0 / 9007199254740992.0);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

#endif /* WMR_SENSOR_NOISE_H */
