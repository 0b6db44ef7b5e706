/* Minimal formatted output without printf: newlib's printf would pull in
 * double arithmetic (varargs promote float to double), which the firmware
 * must not link. */
#ifndef MCU_PRINT_H
#define MCU_PRINT_H

#include <stdint.h>

void print_str(const char *s);
void print_u32(uint32_t v);
void print_i32(int32_t v);
void print_hex32(uint32_t v);
/* Seven significant digits, "%.6e" layout. Scaling is done in float, so the
 * last digit can be off by one: for humans. Exact values go out as hex
 * (print_f32_bits) or through binary files. */
void print_f32(float x);
/* The IEEE-754 bit pattern, e.g. 0x3f800000, for exact comparisons. */
void print_f32_bits(float x);
/* "key=value\n" helpers: the tests parse this format. */
void print_kv_u32(const char *key, uint32_t v);
void print_kv_f32(const char *key, float v);

#endif
