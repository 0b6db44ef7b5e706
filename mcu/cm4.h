/* The few Cortex-M core registers (common to ARMv7-M and ARMv8-M) this firmware touches. Hand-written
 * instead of CMSIS so that mcu/ has no third-party dependency. */
#ifndef MCU_CM4_H
#define MCU_CM4_H

#include <stdint.h>

#define CM4_REG(addr) (*(volatile uint32_t *)(addr))

/* SysTick (ARMv7-M ARM, B3.3) */
#define SYST_CSR   CM4_REG(0xE000E010u)
#define SYST_RVR   CM4_REG(0xE000E014u)
#define SYST_CVR   CM4_REG(0xE000E018u)
#define SYST_CSR_ENABLE    (1u << 0)
#define SYST_CSR_TICKINT   (1u << 1)
#define SYST_CSR_CLKSOURCE (1u << 2)   /* 1 = processor clock */
#define SYST_CSR_COUNTFLAG (1u << 16)
#define SYST_MAX_RELOAD    0x00FFFFFFu

/* System control block */
#define SCB_CPACR  CM4_REG(0xE000ED88u)
#define SCB_SHPR3  CM4_REG(0xE000ED20u)   /* SysTick priority in [31:24] */

/* Data watchpoint and trace: probed by cycles_test to document whether
 * QEMU implements CYCCNT. */
#define DEMCR      CM4_REG(0xE000EDFCu)
#define DWT_CTRL   CM4_REG(0xE0001000u)
#define DWT_CYCCNT CM4_REG(0xE0001004u)

/* The core clock (and SysTick's with CLKSOURCE=1) as QEMU models the board,
 * set by board/<target>/board.mk; mps2-an386 runs at 25 MHz. */
#ifndef MCU_CPU_HZ
#define MCU_CPU_HZ 25000000u
#endif

static inline void cm4_dsb_isb(void)
{
    __asm volatile("dsb\n\tisb" ::: "memory");
}

static inline void cm4_irq_disable(void) { __asm volatile("cpsid i" ::: "memory"); }
static inline void cm4_irq_enable(void)  { __asm volatile("cpsie i" ::: "memory"); }
static inline void cm4_wfi(void)         { __asm volatile("wfi" ::: "memory"); }

#endif
