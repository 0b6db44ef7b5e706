/* Streams a replay input file (replay_format.h) through a small buffer:
 * the files are megabytes, the RAM budget is not. */
#ifndef MCU_REPLAY_READER_H
#define MCU_REPLAY_READER_H

#include <stdint.h>

#include "replay_format.h"

#define REPLAY_CHUNK 32u /* records per host read */

typedef struct {
    int fd;
    replay_header_t header;
    float parameters[REPLAY_PARAMETERS];
    replay_input_t buffer[REPLAY_CHUNK];
    uint32_t buffered;  /* records in buffer */
    uint32_t next;      /* index in buffer of the next record */
    uint32_t consumed;  /* records handed out so far */
} replay_reader_t;

/* 0 on success; otherwise a message was printed. */
int replay_open(replay_reader_t *r, const char *path);
/* The next record, or NULL at the end of the file (or on a short read). */
const replay_input_t *replay_next(replay_reader_t *r);
void replay_close(replay_reader_t *r);

#endif
