/* ARM semihosting (BKPT 0xAB) as implemented by QEMU with
 * -semihosting-config enable=on,target=native. Only the calls the firmware
 * needs: console output, host file I/O for replay vectors, the command
 * line (so a test can pass file names), and exit with a status. */
#ifndef MCU_SEMIHOSTING_H
#define MCU_SEMIHOSTING_H

#include <stddef.h>
#include <stdint.h>

enum {
    SH_SYS_OPEN = 0x01,
    SH_SYS_CLOSE = 0x02,
    SH_SYS_WRITEC = 0x03,
    SH_SYS_WRITE0 = 0x04,
    SH_SYS_WRITE = 0x05,
    SH_SYS_READ = 0x06,
    SH_SYS_FLEN = 0x0C,
    SH_SYS_GET_CMDLINE = 0x15,
    SH_SYS_EXIT = 0x18,
    SH_SYS_EXIT_EXTENDED = 0x20,
};

/* Reason code that QEMU maps to a normal exit; with SYS_EXIT_EXTENDED the
 * subcode becomes QEMU's process exit status. */
#define SH_ADP_STOPPED_APPLICATION_EXIT 0x20026u
#define SH_ADP_STOPPED_RUNTIME_ERROR    0x20023u

/* fopen()-style modes as the semihosting spec numbers them. */
enum { SH_MODE_RB = 1, SH_MODE_WB = 5 };

uint32_t sh_call(uint32_t op, const void *arg);

void sh_write0(const char *s);
void sh_writec(char c);
/* Returns a host handle >= 0, or -1. */
int sh_open(const char *path, int mode);
int sh_close(int fd);
/* Both return the number of bytes transferred (not the spec's "bytes left"). */
size_t sh_read(int fd, void *buf, size_t n);
size_t sh_write(int fd, const void *buf, size_t n);
long sh_flen(int fd);
/* Copies the NUL-terminated command line into buf; returns 0 on success. */
int sh_get_cmdline(char *buf, size_t size);
__attribute__((noreturn)) void sh_exit(int status);

#endif
