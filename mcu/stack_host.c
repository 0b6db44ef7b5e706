/* x86 build: the OS owns the stack, so there is nothing painted to scan. */
#include <stdint.h>

uint32_t stack_high_water_bytes(void) { return 0u; }
uint32_t stack_size_bytes(void) { return 0u; }
