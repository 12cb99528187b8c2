/*
 * The replay of recorded control steps through the onboard library, free of host calls
 * (no libc, no I/O): the same code runs on the host (replay_main.c) and on the boards
 * (crates/cdock-firmware/c/firmware.c, in QEMU).
 */
#ifndef CDOCK_REPLAY_H
#define CDOCK_REPLAY_H

#include "cdock_onboard.h"

/* One recorded control instant: its window (the workspace is initialised afresh at the
 * first frame of each window), its control step k, and what the step is given. */
typedef struct cdock_replay_frame {
    uint32_t window;
    uint32_t step;
    cdock_input input;
} cdock_replay_frame;

/* Called after each step with its frame, status and output. */
typedef void (*cdock_replay_sink)(void *ctx, const cdock_replay_frame *frame,
                                  cdock_status status, const cdock_output *output);

/* The events of cdock_replay's loop that a caller can hook to time or measure the library's
 * calls (the board's runner repaints the stack and reads its clock at each): */
#define CDOCK_REPLAY_BEFORE_INIT 0 /* just before cdock_init */
#define CDOCK_REPLAY_AFTER_INIT 1  /* just after cdock_init (also when it failed) */
#define CDOCK_REPLAY_BEFORE_STEP 2 /* just before cdock_step (the sink follows it) */

/* Called at each CDOCK_REPLAY_* event. */
typedef void (*cdock_replay_event)(void *ctx, int event);

/* Steps through frames[0..count) in order on `workspace`, calling cdock_init with `config`
 * at the first frame of each window and `sink` after every step; `event` (may be NULL) is
 * called at each CDOCK_REPLAY_* event. Returns CDOCK_OK, or the first status of cdock_init
 * that is not CDOCK_OK (the replay then stops). */
cdock_status cdock_replay(const cdock_config *config, void *workspace, size_t workspace_size,
                          const cdock_replay_frame *frames, size_t count,
                          cdock_replay_event event, cdock_replay_sink sink, void *ctx);

/* Bytes cdock_replay_format needs at most. */
#define CDOCK_REPLAY_LINE_MAX 8192

/* Writes one report line for a step into buf (NUL-terminated, at most cap bytes):
 * "S <window> <step> <status> <name>=<hex> ...\n", every field of cdock_output by name
 * (arrays as name[i]) with the hex of its bit pattern (doubles as their 64-bit IEEE 754
 * pattern, integers as their value), 16 hex digits each. Returns the length written, or 0
 * if cap is too small. */
size_t cdock_replay_format(char *buf, size_t cap, const cdock_replay_frame *frame,
                           cdock_status status, const cdock_output *output);

/* As cdock_replay_format, with the line's tag and its two numbers given:
 * "<tag> <a> <b> <status> <name>=<hex> ...\n" (cdock_replay_format writes tag 'S' with the
 * frame's window and step; the board's cdock_allocate calls are reported as 'A' lines with
 * the layout and the input's index). */
size_t cdock_replay_format_line(char *buf, size_t cap, char tag, uint32_t a, uint32_t b,
                                cdock_status status, const cdock_output *output);

#endif /* CDOCK_REPLAY_H */
