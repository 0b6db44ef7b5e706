/* x86 build of hostio.h: plain stdio, and the real main(). */
#include "hostio.h"

#include <stdio.h>
#include <stdlib.h>

#define HOSTIO_MAX_FILES 8

static FILE *s_files[HOSTIO_MAX_FILES];

static int put_file(FILE *f)
{
    if (f == NULL) {
        return -1;
    }
    for (int i = 0; i < HOSTIO_MAX_FILES; ++i) {
        if (s_files[i] == NULL) {
            s_files[i] = f;
            return i;
        }
    }
    fclose(f);
    return -1;
}

static FILE *get_file(int fd)
{
    return (fd >= 0 && fd < HOSTIO_MAX_FILES) ? s_files[fd] : NULL;
}

void hostio_puts(const char *s) { fputs(s, stdout); }

int hostio_open_read(const char *path) { return put_file(fopen(path, "rb")); }

int hostio_open_write(const char *path) { return put_file(fopen(path, "wb")); }

size_t hostio_read(int fd, void *buf, size_t n)
{
    FILE *f = get_file(fd);
    return f ? fread(buf, 1, n, f) : 0u;
}

size_t hostio_write(int fd, const void *buf, size_t n)
{
    FILE *f = get_file(fd);
    return f ? fwrite(buf, 1, n, f) : 0u;
}

void hostio_close(int fd)
{
    FILE *f = get_file(fd);
    if (f) {
        fclose(f);
        s_files[fd] = NULL;
    }
}

void hostio_exit(int status)
{
    fflush(stdout);
    exit(status);
}

int main(int argc, char *argv[])
{
    int rc = app_main(argc, argv);
    fflush(stdout);
    return rc;
}
