/* Stack high-water mark by painting: Reset_Handler fills the unused stack
 * with STACK_PAINT before main, so the deepest word ever written is the
 * lowest one that no longer holds the pattern. Measured, not bounded: it
 * only covers the paths this run took (the .su/call-graph figure in
 * `make report` is the static side). */
#ifndef MCU_STACK_H
#define MCU_STACK_H

#include <stdint.h>

#define STACK_PAINT 0xC0FFEE5Au

extern uint32_t __stack_bottom[];
extern uint32_t __stack_top[];

/* Bytes of stack ever used since reset. */
uint32_t stack_high_water_bytes(void);
/* Bytes reserved for the stack by the linker script. */
uint32_t stack_size_bytes(void);

#endif
