/* Deterministic instruction counting on QEMU with -icount shift=S.
 *
 * QEMU has no DWT->CYCCNT (cycles_test probes and prints it), so the clock
 * is SysTick: with icount, every retired instruction advances virtual time
 * by 2^S ns, and SysTick counts virtual time at MCU_CPU_HZ (40 ns per
 * count). One count is thus 40 / 2^S instructions: a single reading at
 * S = 0 is quantised to 40 instructions, and averaging over `reps` calls
 * brings that below one instruction. These are retired instructions, not
 * Cortex-M4 cycles (no wait states, no pipeline refills, no FPU latency):
 * cycle_estimate.py estimates those. On the mps3-an547 (32 MHz) one count
 * is 31.25 instructions, which the picosecond arithmetic below keeps exact. */
#ifndef MCU_CYCLES_H
#define MCU_CYCLES_H

#include <stdint.h>

#include "cm4.h"

#ifndef MCU_ICOUNT_SHIFT
#define MCU_ICOUNT_SHIFT 0 /* must match -icount shift= in the Makefile */
#endif
#define CYCLES_NS_PER_COUNT (1000000000u / MCU_CPU_HZ) /* rounded down */

/* SysTick counts -> virtual nanoseconds x 1000, exact for any clock that
 * divides 10^12 Hz (every board's does). */
static inline uint64_t cycles_counts_to_picoseconds(uint32_t counts)
{
    return (uint64_t)counts * (1000000000000u / MCU_CPU_HZ);
}

typedef void (*cycles_fn_t)(void *arg);

/* Mean retired instructions per fn(arg) over reps calls, in units of 1/1000
 * instruction. The harness cost (loop, indirect call, and the return of an
 * empty function) is measured the same way and subtracted. Takes SysTick
 * over (free-running, no interrupt): call it with the HAL stopped. Returns
 * UINT32_MAX if the measurement would wrap the 24-bit counter. */
uint32_t cycles_measure_milli(cycles_fn_t fn, void *arg, uint32_t reps);

/* In-situ reading while the HAL runs SysTick at the control rate: counts
 * since the current period began (the counter runs down from SYST_RVR). */
static inline uint32_t cycles_count_in_period(void)
{
    return SYST_RVR - SYST_CVR;
}

/* Free-running mode for many short single-shot readings (e.g. one per
 * replayed sample): the phase of each reading against the 40-instruction
 * count is then effectively random, so a mean over many readings is not
 * biased by the quantisation. Takes SysTick over like cycles_measure_milli. */
static inline void cycles_free_run_start(void)
{
    SYST_CSR = 0u;
    SYST_RVR = SYST_MAX_RELOAD;
    SYST_CVR = 0u;
    SYST_CSR = SYST_CSR_CLKSOURCE | SYST_CSR_ENABLE;
}

static inline uint32_t cycles_read(void) { return SYST_CVR; }

/* Counts between two cycles_read() values (down-counter, 24-bit wrap). */
static inline uint32_t cycles_counts_between(uint32_t first, uint32_t second)
{
    return (first - second) & SYST_MAX_RELOAD;
}

/* SysTick counts -> instructions (quantised, see above). */
static inline uint32_t cycles_counts_to_insn(uint32_t counts)
{
    return (uint32_t)((cycles_counts_to_picoseconds(counts) / 1000u) >> MCU_ICOUNT_SHIFT);
}

#endif
