/*
 * fault.c - fault injection on a run's frames (fault.h).
 */
#include "sim/fault.h"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include "core/frame.h"

struct held {
    uint32_t id;
    int full;
    struct simrun_frame fr;
};

struct fault {
    struct fault_spec spec;
    gsl_rng *rng;
    uint64_t reads, next_k, next_err;
    uint32_t foreign_id;
    struct held held[FAULT_MAX_IDS];
    size_t nheld;
    struct simrun_frame stuck_last; /* the stuck gyro's frame of the read before the fault */
    int has_last;
    struct fault_counts c;
};

static int parse_prob(const char *s, double *p)
{
    char *end;
    errno = 0;
    *p = strtod(s, &end);
    return end == s || *end || errno || !(*p >= 0.0 && *p <= 1.0) ? -EINVAL : 0;
}

/* An unsigned decimal integer ending at @stop (or at the NUL when @stop is 0). */
static int parse_u64(const char *s, char stop, uint64_t *v, const char **rest)
{
    char *end;
    if (*s < '0' || *s > '9')
        return -EINVAL;
    errno = 0;
    *v = strtoull(s, &end, 10);
    if (errno || *end != stop)
        return -EINVAL;
    if (rest)
        *rest = *end ? end + 1 : end;
    return 0;
}

static int parse_item(const char *key, const char *val, struct fault_spec *sp)
{
    const char *rest;
    if (!strcmp(key, "drop"))
        return parse_prob(val, &sp->drop);
    if (!strcmp(key, "dup"))
        return parse_prob(val, &sp->dup);
    if (!strcmp(key, "reorder"))
        return parse_prob(val, &sp->reorder);
    if (!strcmp(key, "corrupt"))
        return parse_prob(val, &sp->corrupt);
    if (!strcmp(key, "foreign"))
        return parse_prob(val, &sp->foreign);
    if (!strcmp(key, "errframes"))
        return parse_u64(val, 0, &sp->errframes, NULL);
    if (!strcmp(key, "burst"))
        return parse_u64(val, '@', &sp->burst_len, &rest) || sp->burst_len == 0 ||
                       parse_u64(rest, 0, &sp->burst_at, NULL)
                   ? -EINVAL
                   : 0;
    if (!strcmp(key, "stuck")) {
        const char *at = strchr(val, '@');
        size_t len = at ? (size_t)(at - val) : 0;
        if (!at || len == 0 || len >= sizeof sp->stuck_gyro)
            return -EINVAL;
        memcpy(sp->stuck_gyro, val, len);
        sp->stuck_gyro[len] = '\0';
        return parse_u64(at + 1, '+', &sp->stuck_at, &rest) || sp->stuck_at == 0 ||
                       parse_u64(rest, 0, &sp->stuck_len, NULL) || sp->stuck_len == 0
                   ? -EINVAL
                   : 0;
    }
    return -EINVAL;
}

int fault_parse(const char *text, struct fault_spec *spec, char *err, size_t errsz)
{
    char buf[256], *save = NULL;

    if (!text || !spec || strlen(text) >= sizeof buf) {
        snprintf(err, errsz, "--fault: missing or too long (at most %zu characters)",
                 sizeof buf - 1);
        return -EINVAL;
    }
    strcpy(buf, text);
    for (char *item = strtok_r(buf, ",", &save); item; item = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(item, '=');
        if (eq)
            *eq = '\0';
        if (!eq || parse_item(item, eq + 1, spec)) {
            if (eq)
                *eq = '=';
            snprintf(err, errsz,
                     "--fault: '%.64s': expected drop=P, burst=L@K, dup=P, reorder=P, "
                     "corrupt=P, stuck=GYRO@K+N (K >= 1), errframes=N or foreign=P (P in 0..1)",
                     item);
            return -EINVAL;
        }
    }
    return 0;
}

int fault_active(const struct fault_spec *s)
{
    return s->drop > 0 || s->dup > 0 || s->reorder > 0 || s->corrupt > 0 || s->foreign > 0 ||
           s->burst_len > 0 || s->stuck_gyro[0] || s->errframes > 0;
}

struct fault *fault_create(const struct fault_spec *spec, uint64_t seed, uint64_t reads,
                           const uint32_t *ids, size_t nids)
{
    struct fault *f;
    uint32_t fid = CAN_SFF_MASK + 1;

    for (uint32_t id = CAN_SFF_MASK + 1; id-- > 0 && fid > CAN_SFF_MASK;) {
        size_t i = 0;
        while (i < nids && ids[i] != id)
            i++;
        if (i == nids)
            fid = id;
    }
    if (!spec || fid > CAN_SFF_MASK) {
        errno = EINVAL;
        return NULL;
    }
    f = calloc(1, sizeof *f);
    if (!f || !(f->rng = gsl_rng_alloc(gsl_rng_mt19937))) {
        free(f);
        errno = ENOMEM;
        return NULL;
    }
    gsl_rng_set(f->rng, (unsigned long)(seed ^ FAULT_SEED_SALT));
    f->spec = *spec;
    f->reads = reads;
    f->foreign_id = fid;
    return f;
}

void fault_destroy(struct fault *f)
{
    if (!f)
        return;
    gsl_rng_free(f->rng);
    free(f);
}

static struct held *held_slot(struct fault *f, uint32_t id)
{
    for (size_t i = 0; i < f->nheld; i++)
        if (f->held[i].id == id)
            return &f->held[i];
    if (f->nheld == FAULT_MAX_IDS)
        return NULL;
    f->held[f->nheld] = (struct held){.id = id};
    return &f->held[f->nheld++];
}

/* The stuck gyro's frame of the read before the fault, with ND = 0 in both words. */
static void stuck_frame(const struct fault *f, struct simrun_frame *fr)
{
    struct frame_raw raw;
    *fr = f->stuck_last;
    if (frame_raw_decode(fr->id, fr->data, fr->len, &raw) == 0) {
        raw.gyro_out &= (uint16_t)~FRAME_WORD_ND;
        raw.temp_out &= (uint16_t)~FRAME_WORD_ND;
        frame_raw_encode(fr->id, &raw, fr->data);
    }
}

/* One raw-mirror frame of read @k; appends what goes out to @out. */
static int apply_raw(struct fault *f, uint64_t k, const struct simrun_frame *in,
                     struct simrun_frame *out, size_t *n)
{
    const struct fault_spec *sp = &f->spec;
    double u_drop = gsl_rng_uniform(f->rng), u_cor = gsl_rng_uniform(f->rng);
    double u_bit = gsl_rng_uniform(f->rng), u_dup = gsl_rng_uniform(f->rng);
    double u_ro = gsl_rng_uniform(f->rng);
    struct held *h = held_slot(f, in->id);
    int was_held = h && h->full;
    bool stuck = sp->stuck_gyro[0] && in->id == sp->stuck_id;
    struct simrun_frame fr = *in;

    if (!h)
        return -EINVAL;
    if (stuck && k < sp->stuck_at) {
        f->stuck_last = *in;
        f->has_last = 1;
    }
    if (sp->burst_len && k >= sp->burst_at && k - sp->burst_at < sp->burst_len) {
        f->c.burst++;
    } else if (u_drop < sp->drop) {
        f->c.dropped++;
    } else {
        if (stuck && f->has_last && k >= sp->stuck_at && k - sp->stuck_at < sp->stuck_len) {
            stuck_frame(f, &fr);
            f->c.stuck++;
        }
        if (u_cor < sp->corrupt) {
            unsigned bit = (unsigned)(u_bit * 8.0 * fr.len);
            fr.data[bit / 8] ^= (uint8_t)(1u << (bit % 8));
            f->c.corrupted++;
        }
        if (!was_held && u_ro < sp->reorder) {
            h->fr = fr;
            h->full = 1;
            f->c.reordered++;
            return 0;
        }
        out[(*n)++] = fr;
        if (u_dup < sp->dup) {
            out[(*n)++] = fr;
            f->c.duplicated++;
        }
    }
    if (was_held) {
        out[(*n)++] = h->fr;
        h->full = 0;
    }
    return 0;
}

static struct simrun_frame error_frame(void)
{
    struct simrun_frame e = {.id = CAN_ERR_FLAG | CAN_ERR_CRTL, .len = CAN_ERR_DLC};
    e.data[1] = CAN_ERR_CRTL_RX_WARNING;
    return e;
}

int fault_apply(struct fault *f, uint64_t k, const struct simrun_frame *in, size_t n,
                struct simrun_frame *out, size_t *nout)
{
    const struct fault_spec *sp = &f->spec;

    *nout = 0;
    if (k != f->next_k)
        return -EINVAL;
    f->next_k++;
    for (size_t i = 0; i < n; i++) {
        if (in[i].extended || in[i].len != FRAME_DLC) {
            out[(*nout)++] = in[i]; /* J1939 ARI: untouched */
            continue;
        }
        int err = apply_raw(f, k, &in[i], out, nout);
        if (err)
            return err;
    }
    if (sp->foreign > 0 && gsl_rng_uniform(f->rng) < sp->foreign) {
        struct simrun_frame x = {.id = f->foreign_id, .len = FRAME_DLC};
        for (int b = 0; b < FRAME_DLC; b++)
            x.data[b] = (uint8_t)gsl_rng_uniform_int(f->rng, 256);
        out[(*nout)++] = x;
        f->c.foreign++;
    }
    /* error frame j goes after read floor((j + 1) reads / (N + 1)) */
    while (f->next_err < sp->errframes &&
           (unsigned __int128)(f->next_err + 1) * f->reads / (sp->errframes + 1) <= k) {
        out[(*nout)++] = error_frame();
        f->next_err++;
        f->c.error_frames++;
    }
    return 0;
}

void fault_flush(struct fault *f, struct simrun_frame *out, size_t *nout)
{
    *nout = 0;
    for (size_t i = 0; i < f->nheld; i++)
        if (f->held[i].full) {
            out[(*nout)++] = f->held[i].fr;
            f->held[i].full = 0;
        }
}

const struct fault_counts *fault_counts(const struct fault *f)
{
    return &f->c;
}

void fault_format_counts(const struct fault_counts *c, char *buf, size_t size)
{
    snprintf(buf, size,
             "dropped %llu, burst %llu, duplicated %llu, reordered %llu, corrupted %llu, "
             "stuck %llu, error frames %llu, foreign %llu",
             (unsigned long long)c->dropped, (unsigned long long)c->burst,
             (unsigned long long)c->duplicated, (unsigned long long)c->reordered,
             (unsigned long long)c->corrupted, (unsigned long long)c->stuck,
             (unsigned long long)c->error_frames, (unsigned long long)c->foreign);
}
