/*
 * The board's C program: the replay loop of crates/cdock-onboard/c/replay.c (the same file
 * the host's C test runs) over the control instants recorded from a host run (frames.h),
 * with the configuration `cdock export onboard scenarios/hybrid.toml` writes (config.h);
 * then the cold allocations (cdock_allocate) of a sample of demands from the whole docking
 * with three layouts of that configuration (demands.h); cdock-firmware-host writes all three
 * headers into the build folder. The Rust side (src/main.rs) is the
 * start-up (cortex-m-rt), the clock and stack measurements around the library's calls and the
 * semihosting output: it calls cdock_firmware_run and gets each event and step back.
 *
 * Freestanding: no C library (the compiler's stddef.h and stdint.h only). The workspace is a
 * static of CDOCK_WORKSPACE_SIZE bytes; nothing is on the heap.
 */
#include "config.h"
#include "frames.h"
#include "replay.h"

/* One input of the allocation sample: the layout it is allocated with (an index into
 * CDOCK_LAYOUTS), its index in the sample, and the demand. */
typedef struct cdock_firmware_demand {
    uint32_t layout;
    uint32_t index;
    cdock_demand demand;
} cdock_firmware_demand;

#include "demands.h"

/* Called after each cdock_allocate with the input's layout and index, status and output. */
typedef void (*cdock_firmware_allocation_sink)(void *ctx, uint32_t layout, uint32_t index,
                                               cdock_status status, const cdock_output *output);

cdock_status cdock_firmware_run(cdock_replay_event event, cdock_replay_sink sink, void *ctx);
size_t cdock_firmware_frame_count(void);
size_t cdock_firmware_workspace_size(void);
const unsigned char *cdock_firmware_config(size_t *size);
const char *cdock_firmware_format(const cdock_replay_frame *frame, cdock_status status,
                                  const cdock_output *output, size_t *len);
cdock_status cdock_firmware_allocate(cdock_replay_event event, cdock_firmware_allocation_sink sink,
                                     void *ctx, size_t part, size_t parts);
size_t cdock_firmware_part_count(size_t part, size_t parts);
size_t cdock_firmware_demand_count(void);
const unsigned char *cdock_firmware_layout(size_t layout, size_t *size);
const char *cdock_firmware_format_allocation(uint32_t layout, uint32_t index, cdock_status status,
                                             const cdock_output *output, size_t *len);

_Alignas(CDOCK_WORKSPACE_ALIGN) static unsigned char WORKSPACE[CDOCK_WORKSPACE_SIZE];

/* One report line (cdock_replay_format), in a static: not on the stack of the steps. */
static char LINE[CDOCK_REPLAY_LINE_MAX];

/* Replays every frame of frames.h with CDOCK_CONFIG on the workspace (cdock_replay). */
cdock_status cdock_firmware_run(cdock_replay_event event, cdock_replay_sink sink, void *ctx) {
    return cdock_replay(&CDOCK_CONFIG, WORKSPACE, sizeof WORKSPACE, CDOCK_FRAMES,
                        cdock_firmware_frame_count(), event, sink, ctx);
}

/* Number of frames in frames.h. */
size_t cdock_firmware_frame_count(void) {
    return sizeof CDOCK_FRAMES / sizeof CDOCK_FRAMES[0];
}

/* Bytes of the workspace the program gives the library. */
size_t cdock_firmware_workspace_size(void) {
    return sizeof WORKSPACE;
}

/* The bytes of CDOCK_CONFIG (the runner compares them with the configuration the host
 * reference used) and their number. */
const unsigned char *cdock_firmware_config(size_t *size) {
    *size = sizeof CDOCK_CONFIG;
    return (const unsigned char *)&CDOCK_CONFIG;
}

/* A step's report line (replay.h's format, NUL-terminated) and its length in *len, 0 if it
 * did not fit. */
const char *cdock_firmware_format(const cdock_replay_frame *frame, cdock_status status,
                                  const cdock_output *output, size_t *len) {
    *len = cdock_replay_format(LINE, sizeof LINE, frame, status, output);
    return LINE;
}

/* Number of layouts in demands.h. */
#define LAYOUT_COUNT (sizeof CDOCK_LAYOUTS / sizeof CDOCK_LAYOUTS[0])

/* The cold allocation of the demands i of demands.h with i % parts == part (the runner runs
 * the parts in parallel) on the workspace: cdock_init with the input's layout whenever it
 * changes (not reported to `event`), `event` with CDOCK_REPLAY_BEFORE_STEP just before each
 * cdock_allocate and `sink` just after. Returns CDOCK_OK, or the first status of cdock_init
 * that is not CDOCK_OK (CDOCK_ERR_NULL_CONFIG for a layout index outside CDOCK_LAYOUTS). */
cdock_status cdock_firmware_allocate(cdock_replay_event event, cdock_firmware_allocation_sink sink,
                                     void *ctx, size_t part, size_t parts) {
    size_t i;
    uint32_t layout = 0;
    int started = 0;
    for (i = part; i < cdock_firmware_demand_count(); i += parts) {
        const cdock_firmware_demand *d = &CDOCK_DEMANDS[i];
        cdock_output out;
        cdock_status s;
        if (!started || d->layout != layout) {
            const cdock_config *c = d->layout < LAYOUT_COUNT ? &CDOCK_LAYOUTS[d->layout] : NULL;
            s = cdock_init(c, WORKSPACE, sizeof WORKSPACE);
            if (s != CDOCK_OK) {
                return s;
            }
            layout = d->layout;
            started = 1;
        }
        if (event) {
            event(ctx, CDOCK_REPLAY_BEFORE_STEP);
        }
        s = cdock_allocate(WORKSPACE, &d->demand, &out);
        sink(ctx, d->layout, d->index, s, &out);
    }
    return CDOCK_OK;
}

/* Number of demands in demands.h. */
size_t cdock_firmware_demand_count(void) {
    return sizeof CDOCK_DEMANDS / sizeof CDOCK_DEMANDS[0];
}

/* Number of demands i with i % parts == part. */
size_t cdock_firmware_part_count(size_t part, size_t parts) {
    size_t n = cdock_firmware_demand_count();
    return part < n ? (n - part + parts - 1) / parts : 0;
}

/* The bytes of layout `layout`'s configuration in CDOCK_LAYOUTS and their number (NULL and 0
 * past the last). */
const unsigned char *cdock_firmware_layout(size_t layout, size_t *size) {
    if (layout >= LAYOUT_COUNT) {
        *size = 0;
        return NULL;
    }
    *size = sizeof CDOCK_LAYOUTS[layout];
    return (const unsigned char *)&CDOCK_LAYOUTS[layout];
}

/* An allocation's report line ("A <layout> <index> <status> <name>=<hex> ...") and its
 * length in *len, 0 if it did not fit. */
const char *cdock_firmware_format_allocation(uint32_t layout, uint32_t index, cdock_status status,
                                             const cdock_output *output, size_t *len) {
    *len = cdock_replay_format_line(LINE, sizeof LINE, 'A', layout, index, status, output);
    return LINE;
}
