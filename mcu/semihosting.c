#include "semihosting.h"

#include <string.h>

uint32_t sh_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    /* "memory": the host reads and writes the parameter block and buffers. */
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void sh_write0(const char *s) { (void)sh_call(SH_SYS_WRITE0, s); }

void sh_writec(char c) { (void)sh_call(SH_SYS_WRITEC, &c); }

int sh_open(const char *path, int mode)
{
    const uint32_t block[3] = {(uint32_t)path, (uint32_t)mode, (uint32_t)strlen(path)};
    return (int)sh_call(SH_SYS_OPEN, block);
}

int sh_close(int fd)
{
    const uint32_t block[1] = {(uint32_t)fd};
    return (int)sh_call(SH_SYS_CLOSE, block);
}

size_t sh_read(int fd, void *buf, size_t n)
{
    const uint32_t block[3] = {(uint32_t)fd, (uint32_t)buf, (uint32_t)n};
    uint32_t left = sh_call(SH_SYS_READ, block);
    return left > n ? 0u : n - left;
}

size_t sh_write(int fd, const void *buf, size_t n)
{
    const uint32_t block[3] = {(uint32_t)fd, (uint32_t)buf, (uint32_t)n};
    uint32_t left = sh_call(SH_SYS_WRITE, block);
    return left > n ? 0u : n - left;
}

long sh_flen(int fd)
{
    const uint32_t block[1] = {(uint32_t)fd};
    return (long)(int32_t)sh_call(SH_SYS_FLEN, block);
}

int sh_get_cmdline(char *buf, size_t size)
{
    uint32_t block[2] = {(uint32_t)buf, (uint32_t)size};
    return (int)sh_call(SH_SYS_GET_CMDLINE, block);
}

void sh_exit(int status)
{
    /* SYS_EXIT on AArch32 only distinguishes success from failure; the
     * extended call carries the status so QEMU's exit code is the verdict. */
    const uint32_t block[2] = {SH_ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status};
    (void)sh_call(SH_SYS_EXIT_EXTENDED, block);
    /* Only reached if the host lacks SYS_EXIT_EXTENDED: keep pass/fail. */
    (void)sh_call(SH_SYS_EXIT, (const void *)(status == 0 ? SH_ADP_STOPPED_APPLICATION_EXIT
                                                          : SH_ADP_STOPPED_RUNTIME_ERROR));
    for (;;) {
    }
}
