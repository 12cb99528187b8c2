/*
 * The replay loop and its report format (replay.h). Freestanding: no libc calls, so the
 * same file builds for a board without an operating system.
 */
#include "replay.h"

cdock_status cdock_replay(const cdock_config *config, void *workspace, size_t workspace_size,
                          const cdock_replay_frame *frames, size_t count,
                          cdock_replay_event event, cdock_replay_sink sink, void *ctx) {
    size_t i;
    uint32_t window = 0;
    int started = 0;
    for (i = 0; i < count; ++i) {
        const cdock_replay_frame *f = &frames[i];
        cdock_output out;
        cdock_status s;
        if (!started || f->window != window) {
            if (event) {
                event(ctx, CDOCK_REPLAY_BEFORE_INIT);
            }
            s = cdock_init(config, workspace, workspace_size);
            if (event) {
                event(ctx, CDOCK_REPLAY_AFTER_INIT);
            }
            if (s != CDOCK_OK) {
                return s;
            }
            window = f->window;
            started = 1;
        }
        if (event) {
            event(ctx, CDOCK_REPLAY_BEFORE_STEP);
        }
        s = cdock_step(workspace, &f->input, &out);
        sink(ctx, f, s, &out);
    }
    return CDOCK_OK;
}

/* The fields of cdock_output: name, offset, number of elements, and whether they are
 * uint32_t (1) or double (0). */
typedef struct field {
    const char *name;
    size_t offset;
    size_t count;
    int is_u32;
} field;

#define D(f, n) {#f, offsetof(cdock_output, f), n, 0}
#define U(f) {#f, offsetof(cdock_output, f), 1, 1}

static const field FIELDS[] = {
    D(accel_rtn_mps2, 3),
    D(demand_rtn_mps2, 3),
    D(xi, 6),
    D(sigma, 3),
    D(equivalent_rtn_mps2, 3),
    D(switching_rtn_mps2, 3),
    D(reaching_rtn_mps2, 3),
    D(chaser_potential_v, 1),
    D(target_potential_v, 1),
    D(gun_current_a, 1),
    D(thruster_positive_a, CDOCK_MAX_THRUSTERS),
    D(thruster_negative_a, CDOCK_MAX_THRUSTERS),
    D(force_rtn_n, 3),
    D(coulomb_force_rtn_n, 3),
    D(thrust_force_rtn_n, 3),
    D(force_residual_rtn_n, 3),
    D(charge_balance_residual_a, 1),
    D(mass_flow_kg_s, 1),
    D(objective, 1),
    D(status_force_residual_n, 1),
    D(status_charge_residual_a, 1),
    U(saturated),
    U(allocation_status),
    U(thruster_count),
    U(reserved),
};

typedef struct writer {
    char *buf;
    size_t cap;
    size_t len;
    int full;
} writer;

static void put(writer *w, char c) {
    if (w->len + 1 < w->cap) {
        w->buf[w->len++] = c;
    } else {
        w->full = 1;
    }
}

static void puts_(writer *w, const char *s) {
    while (*s) {
        put(w, *s++);
    }
}

static void put_u64_decimal(writer *w, uint64_t x) {
    char digits[20];
    int n = 0;
    do {
        digits[n++] = (char)('0' + (int)(x % 10u));
        x /= 10u;
    } while (x != 0u);
    while (n > 0) {
        put(w, digits[--n]);
    }
}

static void put_i32_decimal(writer *w, int32_t x) {
    if (x < 0) {
        put(w, '-');
        put_u64_decimal(w, (uint64_t)(-(int64_t)x));
    } else {
        put_u64_decimal(w, (uint64_t)x);
    }
}

static void put_hex16(writer *w, uint64_t x) {
    static const char HEX[] = "0123456789abcdef";
    int shift;
    for (shift = 60; shift >= 0; shift -= 4) {
        put(w, HEX[(x >> shift) & 0xfu]);
    }
}

/* The bit pattern of a double, byte by byte (no type punning through pointers). */
static uint64_t bits_of(const unsigned char *p) {
    union {
        double d;
        unsigned char b[sizeof(double)];
        uint64_t u;
    } v;
    size_t i;
    for (i = 0; i < sizeof(double); ++i) {
        v.b[i] = p[i];
    }
    return v.u;
}

static uint64_t u32_of(const unsigned char *p) {
    union {
        uint32_t u;
        unsigned char b[sizeof(uint32_t)];
    } v;
    size_t i;
    for (i = 0; i < sizeof(uint32_t); ++i) {
        v.b[i] = p[i];
    }
    return v.u;
}

size_t cdock_replay_format(char *buf, size_t cap, const cdock_replay_frame *frame,
                           cdock_status status, const cdock_output *output) {
    return cdock_replay_format_line(buf, cap, 'S', frame->window, frame->step, status, output);
}

size_t cdock_replay_format_line(char *buf, size_t cap, char tag, uint32_t a, uint32_t b,
                                cdock_status status, const cdock_output *output) {
    writer w;
    size_t i, k;
    const unsigned char *base = (const unsigned char *)output;
    w.buf = buf;
    w.cap = cap;
    w.len = 0;
    w.full = 0;
    if (cap == 0) {
        return 0;
    }
    put(&w, tag);
    put(&w, ' ');
    put_u64_decimal(&w, a);
    put(&w, ' ');
    put_u64_decimal(&w, b);
    put(&w, ' ');
    put_i32_decimal(&w, status);
    for (i = 0; i < sizeof FIELDS / sizeof FIELDS[0]; ++i) {
        const field *f = &FIELDS[i];
        for (k = 0; k < f->count; ++k) {
            put(&w, ' ');
            puts_(&w, f->name);
            if (f->count > 1) {
                put(&w, '[');
                put_u64_decimal(&w, k);
                put(&w, ']');
            }
            put(&w, '=');
            if (f->is_u32) {
                put_hex16(&w, u32_of(base + f->offset + k * sizeof(uint32_t)));
            } else {
                put_hex16(&w, bits_of(base + f->offset + k * sizeof(double)));
            }
        }
    }
    put(&w, '\n');
    buf[w.len] = '\0';
    return w.full ? 0 : w.len;
}
