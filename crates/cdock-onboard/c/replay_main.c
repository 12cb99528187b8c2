/*
 * Host main of the replay (replay.c): reads the recorded frames from the file named on the
 * command line, replays them with the configuration CDOCK_CONFIG of config.h (written by
 * `cdock export onboard`), prints one line per step (cdock_replay_format), then replays two
 * windows side by side in two workspaces and checks that each gives what it gave alone.
 *
 * Frames file (little-endian): "CDRP", uint32 version 1, uint32 count, then per frame
 * uint32 window, uint32 step and 14 doubles: t_s, target r (3), target v (3), chaser r (3),
 * chaser v (3), chaser mass.
 *
 * Lines: "SIZES config=.. input=.. output=.. workspace=.. align=..", "CONFIG <hex bytes of
 * CDOCK_CONFIG>", "S ..." per step, "INDEPENDENT ok" (or "INDEPENDENT mismatch ..."),
 * "END frames=N". Exit status 0 unless a file or init error stopped it.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config.h"
#include "replay.h"

_Alignas(CDOCK_WORKSPACE_ALIGN) static unsigned char WS_A[CDOCK_WORKSPACE_SIZE];
_Alignas(CDOCK_WORKSPACE_ALIGN) static unsigned char WS_B[CDOCK_WORKSPACE_SIZE];

static uint32_t u32_le(const unsigned char *p) {
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static double f64_le(const unsigned char *p) {
    uint64_t u = 0;
    double d;
    int i;
    for (i = 7; i >= 0; --i) {
        u = (u << 8) | p[i];
    }
    memcpy(&d, &u, sizeof d);
    return d;
}

static cdock_replay_frame *read_frames(const char *path, size_t *count) {
    FILE *f = fopen(path, "rb");
    unsigned char head[12], rec[8 + 14 * 8];
    cdock_replay_frame *frames;
    size_t i, n;
    if (!f) {
        fprintf(stderr, "%s: cannot open\n", path);
        return NULL;
    }
    if (fread(head, 1, sizeof head, f) != sizeof head || memcmp(head, "CDRP", 4) != 0 ||
        u32_le(head + 4) != 1u) {
        fprintf(stderr, "%s: not a CDRP v1 frames file\n", path);
        fclose(f);
        return NULL;
    }
    n = u32_le(head + 8);
    frames = calloc(n ? n : 1, sizeof *frames);
    if (!frames) {
        fclose(f);
        return NULL;
    }
    for (i = 0; i < n; ++i) {
        double v[14];
        int k;
        if (fread(rec, 1, sizeof rec, f) != sizeof rec) {
            fprintf(stderr, "%s: frame %lu is cut short\n", path, (unsigned long)i);
            free(frames);
            fclose(f);
            return NULL;
        }
        for (k = 0; k < 14; ++k) {
            v[k] = f64_le(rec + 8 + 8 * k);
        }
        frames[i].window = u32_le(rec);
        frames[i].step = u32_le(rec + 4);
        frames[i].input.t_s = v[0];
        for (k = 0; k < 3; ++k) {
            frames[i].input.target_r_eci_m[k] = v[1 + k];
            frames[i].input.target_v_eci_mps[k] = v[4 + k];
            frames[i].input.chaser_r_eci_m[k] = v[7 + k];
            frames[i].input.chaser_v_eci_mps[k] = v[10 + k];
        }
        frames[i].input.chaser_mass_kg = v[13];
    }
    fclose(f);
    *count = n;
    return frames;
}

/* The sink of the first pass: prints each line and keeps each output. */
typedef struct kept {
    cdock_output *outputs;
    cdock_status *statuses;
    size_t n;
} kept;

static void print_and_keep(void *ctx, const cdock_replay_frame *frame, cdock_status status,
                           const cdock_output *output) {
    static char line[CDOCK_REPLAY_LINE_MAX];
    kept *k = ctx;
    if (cdock_replay_format(line, sizeof line, frame, status, output) == 0) {
        fprintf(stderr, "report line too long\n");
        exit(2);
    }
    fputs(line, stdout);
    k->outputs[k->n] = *output;
    k->statuses[k->n] = status;
    k->n++;
}

int main(int argc, char **argv) {
    size_t count = 0, i, a, b, a_end, b_end, mismatches = 0;
    cdock_replay_frame *frames;
    kept k;
    cdock_status s;
    const unsigned char *bytes = (const unsigned char *)&CDOCK_CONFIG;
    if (argc != 2) {
        fprintf(stderr, "usage: %s FRAMES.bin\n", argv[0]);
        return 2;
    }
    frames = read_frames(argv[1], &count);
    if (!frames) {
        return 2;
    }
    printf("SIZES config=%lu input=%lu output=%lu workspace=%lu align=%lu\n",
           (unsigned long)sizeof(cdock_config), (unsigned long)sizeof(cdock_input),
           (unsigned long)sizeof(cdock_output), (unsigned long)CDOCK_WORKSPACE_SIZE,
           (unsigned long)CDOCK_WORKSPACE_ALIGN);
    printf("CONFIG ");
    for (i = 0; i < sizeof CDOCK_CONFIG; ++i) {
        printf("%02x", bytes[i]);
    }
    printf("\n");

    k.outputs = calloc(count ? count : 1, sizeof *k.outputs);
    k.statuses = calloc(count ? count : 1, sizeof *k.statuses);
    k.n = 0;
    if (!k.outputs || !k.statuses) {
        return 2;
    }
    s = cdock_replay(&CDOCK_CONFIG, WS_A, sizeof WS_A, frames, count, NULL, print_and_keep,
                     &k);
    if (s != CDOCK_OK) {
        printf("INIT %d %s\n", (int)s, cdock_status_name(s));
        return 1;
    }

    /* Two workspaces side by side: the first window in A, the second in B, stepped
     * alternately; each output must be the one of the replay above, byte for byte. */
    a = 0;
    for (a_end = a; a_end < count && frames[a_end].window == frames[a].window; ++a_end) {
    }
    b = a_end;
    for (b_end = b; b_end < count && frames[b_end].window == frames[b].window; ++b_end) {
    }
    if (cdock_init(&CDOCK_CONFIG, WS_A, sizeof WS_A) != CDOCK_OK ||
        cdock_init(&CDOCK_CONFIG, WS_B, sizeof WS_B) != CDOCK_OK || b == b_end) {
        printf("INDEPENDENT cannot start (need two windows)\n");
    } else {
        while (a < a_end || b < b_end) {
            cdock_output out;
            if (a < a_end) {
                s = cdock_step(WS_A, &frames[a].input, &out);
                if (s != k.statuses[a] || memcmp(&out, &k.outputs[a], sizeof out) != 0) {
                    ++mismatches;
                }
                ++a;
            }
            if (b < b_end) {
                s = cdock_step(WS_B, &frames[b].input, &out);
                if (s != k.statuses[b] || memcmp(&out, &k.outputs[b], sizeof out) != 0) {
                    ++mismatches;
                }
                ++b;
            }
        }
        if (mismatches == 0) {
            printf("INDEPENDENT ok steps=%lu\n", (unsigned long)(a_end + (b_end - a_end)));
        } else {
            printf("INDEPENDENT mismatch steps=%lu\n", (unsigned long)mismatches);
        }
    }
    printf("END frames=%lu\n", (unsigned long)count);
    free(frames);
    free(k.outputs);
    free(k.statuses);
    return 0;
}
