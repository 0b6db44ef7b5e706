/* Reset and exception entry for every Cortex-M board (board/<target>/). */
#include <stdint.h>

#include "cm4.h"
#include "hostio.h"
#include "print.h"
#include "semihosting.h"
#include "stack.h"

extern uint32_t __data_load[], __data_start[], __data_end[];
extern uint32_t __bss_start[], __bss_end[];

void Reset_Handler(void);
void Default_Handler(void);
void HardFault_Handler(void);
void NMI_Handler(void) __attribute__((weak, alias("Default_Handler")));
void MemManage_Handler(void) __attribute__((weak, alias("HardFault_Handler")));
void BusFault_Handler(void) __attribute__((weak, alias("HardFault_Handler")));
void UsageFault_Handler(void) __attribute__((weak, alias("HardFault_Handler")));
void SVC_Handler(void) __attribute__((weak, alias("Default_Handler")));
void PendSV_Handler(void) __attribute__((weak, alias("Default_Handler")));
void SysTick_Handler(void) __attribute__((weak, alias("Default_Handler")));

/* Exit statuses chosen so a test can tell a crash from a failed verdict. */
enum { EXIT_HARDFAULT = 90, EXIT_UNEXPECTED_IRQ = 91 };

typedef void (*vector_t)(void);

/* 16 core exceptions + the 32 mps2 IRQs, all of which land in Default_Handler. */
__attribute__((section(".vectors"), used)) static const vector_t vectors[16 + 32] = {
    [0] = (vector_t)__stack_top,
    [1] = Reset_Handler,
    [2] = NMI_Handler,
    [3] = HardFault_Handler,
    [4] = MemManage_Handler,
    [5] = BusFault_Handler,
    [6] = UsageFault_Handler,
    [11] = SVC_Handler,
    [14] = PendSV_Handler,
    [15] = SysTick_Handler,
    [16 ... 47] = Default_Handler,
};

/* Faults end the run with a distinct status instead of hanging QEMU. */
void HardFault_Handler(void)
{
    sh_write0("FAULT: HardFault\n");
    sh_exit(EXIT_HARDFAULT);
}

void Default_Handler(void)
{
    sh_write0("FAULT: unexpected exception\n");
    sh_exit(EXIT_UNEXPECTED_IRQ);
}

/* The command line QEMU was given via -semihosting-config arg=..., split on
 * spaces (file names with spaces are not supported). */
#define CMDLINE_MAX 256
#define ARGV_MAX 8

int main(void)
{
    static char cmdline[CMDLINE_MAX];
    static char *argv[ARGV_MAX + 1];
    int argc = 0;

    if (sh_get_cmdline(cmdline, sizeof cmdline) != 0) {
        cmdline[0] = '\0';
    }
    for (char *p = cmdline; *p != '\0' && argc < ARGV_MAX;) {
        while (*p == ' ') {
            *p++ = '\0';
        }
        if (*p == '\0') {
            break;
        }
        argv[argc++] = p;
        while (*p != '\0' && *p != ' ') {
            ++p;
        }
    }
    argv[argc] = 0;
    const int status = app_main(argc, argv);
    /* Every firmware reports its stack high-water, so `make report` can too. */
    print_kv_u32("stack_used_bytes", stack_high_water_bytes());
    return status;
}

static void __attribute__((noreturn, used)) reset_c(void)
{
    /* Paint below the current frame only: everything above SP is live. */
    uint32_t *sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    for (uint32_t *p = __stack_bottom; p < sp - 8; ++p) {
        *p = STACK_PAINT;
    }

    const uint32_t *src = __data_load;
    for (uint32_t *dst = __data_start; dst < __data_end;) {
        *dst++ = *src++;
    }
    for (uint32_t *dst = __bss_start; dst < __bss_end;) {
        *dst++ = 0u;
    }

    sh_exit(main());
}

/* Naked so that not a single compiler-generated instruction (which at -O2
 * with the hard-float ABI may use VFP registers) runs before CP10/CP11 are
 * granted full access; otherwise the first float op is a UsageFault. */
__attribute__((naked, noreturn)) void Reset_Handler(void)
{
#if defined(__ARM_FP)
    __asm volatile(
        "ldr r0, =0xE000ED88\n\t"   /* SCB->CPACR */
        "ldr r1, [r0]\n\t"
        "orr r1, r1, #(0xF << 20)\n\t" /* CP10, CP11: full access */
        "str r1, [r0]\n\t"
        "dsb\n\t"
        "isb\n\t"
        "b reset_c\n\t");
#else
    /* No FPU (Cortex-M3, soft float): nothing to grant. */
    __asm volatile("b reset_c\n\t");
#endif
}
