#include "stack.h"

uint32_t stack_high_water_bytes(void)
{
    const uint32_t *p = __stack_bottom;
    while (p < __stack_top && *p == STACK_PAINT) {
        ++p;
    }
    return (uint32_t)((const uint8_t *)__stack_top - (const uint8_t *)p);
}

uint32_t stack_size_bytes(void)
{
    return (uint32_t)((const uint8_t *)__stack_top - (const uint8_t *)__stack_bottom);
}
