/*
 * The board's C program: the replay loop of crates/cdock-onboard/c/replay.c (the same file
 * the host's C test runs) over the control instants recorded from a host run (frames.h),
 * with the configuration `cdock export onboard scenarios/hybrid.toml` writes (config.h);
 * cdock-firmware-host writes both into the build folder. The Rust side (src/main.rs) is the
 * start-up (cortex-m-rt), the clock and stack measurements around the library's calls and the
 * semihosting output: it calls cdock_firmware_run and gets each event and step back.
 *
 * Freestanding: no C library (the compiler's stddef.h and stdint.h only). The workspace is a
 * static of CDOCK_WORKSPACE_SIZE bytes; nothing is on the heap.
 */
#include "config.h"
#include "frames.h"
#include "replay.h"

cdock_status cdock_firmware_run(cdock_replay_event event, cdock_replay_sink sink, void *ctx);
size_t cdock_firmware_frame_count(void);
size_t cdock_firmware_workspace_size(void);
const unsigned char *cdock_firmware_config(size_t *size);
const char *cdock_firmware_format(const cdock_replay_frame *frame, cdock_status status,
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
