#include "print.h"

#include <string.h>

#include "hostio.h"

void print_str(const char *s) { hostio_puts(s); }

void print_u32(uint32_t v)
{
    char buf[11];
    char *p = buf + sizeof buf;
    *--p = '\0';
    do {
        *--p = (char)('0' + v % 10u);
        v /= 10u;
    } while (v != 0u);
    hostio_puts(p);
}

void print_i32(int32_t v)
{
    if (v < 0) {
        hostio_puts("-");
        print_u32(0u - (uint32_t)v);
    } else {
        print_u32((uint32_t)v);
    }
}

void print_hex32(uint32_t v)
{
    char buf[11] = "0x";
    for (int i = 0; i < 8; ++i) {
        buf[2 + i] = "0123456789abcdef"[(v >> (28 - 4 * i)) & 0xFu];
    }
    buf[10] = '\0';
    hostio_puts(buf);
}

void print_f32_bits(float x)
{
    uint32_t bits;
    memcpy(&bits, &x, sizeof bits);
    print_hex32(bits);
}

void print_f32(float x)
{
    uint32_t bits;
    memcpy(&bits, &x, sizeof bits);
    const int negative = (int)(bits >> 31);
    const uint32_t exp_bits = (bits >> 23) & 0xFFu;
    const uint32_t frac = bits & 0x7FFFFFu;

    if (exp_bits == 0xFFu) {
        hostio_puts(frac != 0u ? "nan" : (negative ? "-inf" : "inf"));
        return;
    }
    if (negative) {
        hostio_puts("-");
    }
    float a = negative ? -x : x;
    int e10 = 0;
    if (a != 0.0f) {
        while (a >= 10.0f) {
            a /= 10.0f;
            ++e10;
        }
        while (a < 1.0f) {
            a *= 10.0f;
            --e10;
        }
    }
    uint32_t m = (uint32_t)(a * 1e6f + 0.5f);
    if (m >= 10000000u) {
        m /= 10u;
        ++e10;
    }
    char buf[16];
    char *p = buf;
    *p++ = (char)('0' + m / 1000000u);
    *p++ = '.';
    for (uint32_t div = 100000u; div != 0u; div /= 10u) {
        *p++ = (char)('0' + (m / div) % 10u);
    }
    *p++ = 'e';
    *p++ = e10 < 0 ? '-' : '+';
    const int ae = e10 < 0 ? -e10 : e10;
    *p++ = (char)('0' + ae / 10);
    *p++ = (char)('0' + ae % 10);
    *p = '\0';
    hostio_puts(buf);
}

void print_kv_u32(const char *key, uint32_t v)
{
    hostio_puts(key);
    hostio_puts("=");
    print_u32(v);
    hostio_puts("\n");
}

void print_kv_f32(const char *key, float v)
{
    hostio_puts(key);
    hostio_puts("=");
    print_f32(v);
    hostio_puts("\n");
}
