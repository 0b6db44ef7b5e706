#include "cycles.h"

static void __attribute__((noinline)) empty_call(void *arg)
{
    (void)arg;
    __asm volatile("" ::: "memory");
}

/* SysTick counts spent in reps calls, or UINT32_MAX if it wrapped. */
static uint32_t __attribute__((noinline)) counts_for(cycles_fn_t fn, void *arg, uint32_t reps)
{
    /* Restart from the top so every measurement has the full 24-bit range;
     * writing CVR clears it and COUNTFLAG, and the next count reloads it. */
    SYST_CVR = 0u;
    while (SYST_CVR == 0u) {
    }
    (void)SYST_CSR;
    const uint32_t start = SYST_CVR;
    for (uint32_t i = 0; i < reps; ++i) {
        fn(arg);
    }
    const uint32_t end = SYST_CVR;
    if ((SYST_CSR & SYST_CSR_COUNTFLAG) != 0u) {
        return UINT32_MAX;
    }
    return start - end;
}

uint32_t cycles_measure_milli(cycles_fn_t fn, void *arg, uint32_t reps)
{
    if (reps == 0u) {
        return UINT32_MAX;
    }
    SYST_CSR = 0u;
    SYST_RVR = SYST_MAX_RELOAD;
    SYST_CSR = SYST_CSR_CLKSOURCE | SYST_CSR_ENABLE;

    const uint32_t base = counts_for(empty_call, 0, reps);
    const uint32_t total = counts_for(fn, arg, reps);
    SYST_CSR = 0u;
    if (base == UINT32_MAX || total == UINT32_MAX || total < base) {
        return UINT32_MAX;
    }
    const uint64_t pico = cycles_counts_to_picoseconds(total - base);
    return (uint32_t)((pico >> MCU_ICOUNT_SHIFT) / reps);
}
