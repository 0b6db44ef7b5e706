/* Semihosting file round trip: reads little-endian float32 values from
 * argv[1], writes 2*x + 1 for each to argv[2]. The replay PIL firmware
 * moves its vectors the same way; this keeps that path tested on its own. */
#include <stdint.h>

#include "hostio.h"
#include "print.h"

#define CHUNK 64 /* values per read: small, since RAM is the scarce thing */

int app_main(int argc, char *argv[])
{
    if (argc < 3) {
        print_str("usage: file_echo IN OUT\n");
        return 64;
    }
    const int in = hostio_open_read(argv[1]);
    const int out = hostio_open_write(argv[2]);
    if (in < 0 || out < 0) {
        print_str("open failed\n");
        return 65;
    }
    float buf[CHUNK];
    uint32_t count = 0u;
    for (;;) {
        const size_t got = hostio_read(in, buf, sizeof buf);
        const size_t n = got / sizeof buf[0];
        for (size_t i = 0; i < n; ++i) {
            buf[i] = 2.0f * buf[i] + 1.0f;
        }
        if (hostio_write(out, buf, n * sizeof buf[0]) != n * sizeof buf[0]) {
            print_str("write failed\n");
            return 66;
        }
        count += (uint32_t)n;
        if (got < sizeof buf) {
            break;
        }
    }
    hostio_close(in);
    hostio_close(out);
    print_kv_u32("values", count);
    return 0;
}
