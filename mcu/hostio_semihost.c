#include "hostio.h"
#include "semihosting.h"

void hostio_puts(const char *s) { sh_write0(s); }

int hostio_open_read(const char *path) { return sh_open(path, SH_MODE_RB); }

int hostio_open_write(const char *path) { return sh_open(path, SH_MODE_WB); }

size_t hostio_read(int fd, void *buf, size_t n) { return sh_read(fd, buf, n); }

size_t hostio_write(int fd, const void *buf, size_t n) { return sh_write(fd, buf, n); }

void hostio_close(int fd) { (void)sh_close(fd); }

void hostio_exit(int status) { sh_exit(status); }
