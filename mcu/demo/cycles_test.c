/* Validates cycles.h on code whose instruction count is known by
 * construction, and records what QEMU does with DWT->CYCCNT. */
#include <stdint.h>

#include "cm4.h"
#include "cycles.h"
#include "print.h"

#define NOP_BLOCK 1000u  /* straight-line nops in nops_1000() */
#define LOOP_ITERS 500u  /* iterations of the 3-instruction loop */

/* Exactly NOP_BLOCK nops plus the return that the empty reference also has. */
static void __attribute__((noinline, naked)) nops_1000(void *arg __attribute__((unused)))
{
    __asm volatile(".rept 1000\n\tnop\n\t.endr\n\tbx lr\n\t");
}

/* 1 (mov) + 3 per iteration (nop, subs, bne) + return. */
static void __attribute__((noinline, naked)) loop_500(void *arg __attribute__((unused)))
{
    __asm volatile(
        "movw r0, #500\n\t"
        "1:\n\t"
        "nop\n\t"
        "subs r0, r0, #1\n\t"
        "bne 1b\n\t"
        "bx lr\n\t");
}

static int check(const char *name, uint32_t milli, uint32_t expected)
{
    const uint32_t tol_milli = 500u; /* half an instruction */
    const int ok = milli != UINT32_MAX &&
                   (milli > expected * 1000u ? milli - expected * 1000u
                                             : expected * 1000u - milli) <= tol_milli;
    print_str(name);
    print_str("_milli_insn=");
    print_u32(milli);
    print_str(" expected=");
    print_u32(expected);
    print_str(ok ? " ok\n" : " BAD\n");
    return ok;
}

int app_main(int argc, char *argv[])
{
    (void)argc;
    (void)argv;
    /* QEMU 7.2 implements no DWT; the registers read as zero. */
    DEMCR |= 1u << 24; /* TRCENA */
    DWT_CTRL |= 1u;    /* CYCCNTENA */
    const uint32_t c0 = DWT_CYCCNT;
    loop_500(0);
    const uint32_t c1 = DWT_CYCCNT;
    print_kv_u32("dwt_cyccnt_delta", c1 - c0);

    int ok = 1;
    ok &= check("nops", cycles_measure_milli(nops_1000, 0, 100u), NOP_BLOCK);
    ok &= check("loop", cycles_measure_milli(loop_500, 0, 100u), 1u + 3u * LOOP_ITERS);
    /* A single call shows the raw quantisation (40 instructions at shift 0). */
    print_kv_u32("nops_single_milli_insn", cycles_measure_milli(nops_1000, 0, 1u));
    print_str(ok ? "VERDICT PASS\n" : "VERDICT FAIL\n");
    return ok ? 0 : 1;
}
