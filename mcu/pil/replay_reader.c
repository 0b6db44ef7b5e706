#include "replay_reader.h"

#include "hostio.h"
#include "print.h"

int replay_open(replay_reader_t *r, const char *path)
{
    r->buffered = r->next = r->consumed = 0u;
    r->fd = hostio_open_read(path);
    if (r->fd < 0) {
        print_str("replay: cannot open input\n");
        return -1;
    }
    const replay_header_t *h = &r->header;
    if (hostio_read(r->fd, &r->header, sizeof r->header) != sizeof r->header ||
        h->magic != REPLAY_MAGIC || h->version != REPLAY_VERSION ||
        h->n_parameters != REPLAY_PARAMETERS ||
        h->record_floats != sizeof(replay_input_t) / sizeof(float)) {
        print_str("replay: bad header (magic, version or layout)\n");
        return -1;
    }
    if (hostio_read(r->fd, r->parameters, sizeof r->parameters) != sizeof r->parameters) {
        print_str("replay: short parameter block\n");
        return -1;
    }
    return 0;
}

const replay_input_t *replay_next(replay_reader_t *r)
{
    if (r->consumed >= r->header.n_records) {
        return 0;
    }
    if (r->next == r->buffered) {
        uint32_t want = r->header.n_records - r->consumed;
        want = want < REPLAY_CHUNK ? want : REPLAY_CHUNK;
        const size_t got = hostio_read(r->fd, r->buffer, want * sizeof(replay_input_t));
        r->buffered = (uint32_t)(got / sizeof(replay_input_t));
        r->next = 0u;
        if (r->buffered == 0u) {
            return 0;
        }
    }
    r->consumed++;
    return &r->buffer[r->next++];
}

void replay_close(replay_reader_t *r)
{
    if (r->fd >= 0) {
        hostio_close(r->fd);
        r->fd = -1;
    }
}
