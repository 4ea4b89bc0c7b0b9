/*
 * busnote.c - a stream's counters in words (busnote.h).
 */
#include "analysis/busnote.h"

#include <linux/can.h>
#include <math.h>

static double foreign_rate(const struct stream_foreign *f)
{
    double dt = (double)(f->last_ts.tv_sec - f->first_ts.tv_sec) +
                1e-9 * (double)(f->last_ts.tv_nsec - f->first_ts.tv_nsec);
    return f->has_ts && f->frames > 1 && dt > 0.0 ? (double)(f->frames - 1) / dt : NAN;
}

static int id_digits(uint32_t id)
{
    return (id & CAN_EFF_FLAG) ? 8 : 3;
}

void busnote_foreign_text(FILE *f, const struct stream *st)
{
    if (!st->nforeign_ids)
        return;
    fprintf(f, "bus: foreign ids (not of this scene):");
    for (size_t i = 0; i < st->nforeign_ids; i++) {
        const struct stream_foreign *x = &st->foreign_ids[i];
        double r = foreign_rate(x);
        fprintf(f, "%s 0x%0*X%s %llu frames", i ? "," : "", id_digits(x->id),
                (unsigned)(x->id & CAN_EFF_MASK), x->fd ? " (FD)" : "",
                (unsigned long long)x->frames);
        if (isfinite(r))
            fprintf(f, " (%.4g /s)", r);
    }
    if (st->foreign_other)
        fprintf(f, "; %llu frames of further ids", (unsigned long long)st->foreign_other);
    fprintf(f, "\n");
}

json_t *busnote_foreign_json(const struct stream *st)
{
    json_t *a = json_array();
    char hex[16];

    for (size_t i = 0; a && i < st->nforeign_ids; i++) {
        const struct stream_foreign *x = &st->foreign_ids[i];
        double r = foreign_rate(x);
        snprintf(hex, sizeof hex, "0x%0*X", id_digits(x->id), (unsigned)(x->id & CAN_EFF_MASK));
        json_array_append_new(a, json_pack("{s:I,s:s,s:b,s:b,s:I,s:o}", "id",
                                           (json_int_t)(x->id & CAN_EFF_MASK), "id_hex", hex,
                                           "extended", (x->id & CAN_EFF_FLAG) != 0, "fd", x->fd,
                                           "frames", (json_int_t)x->frames, "rate_hz",
                                           isfinite(r) ? json_real(r) : json_null()));
    }
    return a;
}

static char *next_note(struct busnote *bn)
{
    return bn->n < BUSNOTE_MAX ? bn->text[bn->n++] : NULL;
}

/* The ARI period the receive-time losses of gyro @g were judged by. */
static void note_ari_period(const struct stream *st, const struct stream_gyro *g, const char *name,
                            struct busnote *bn)
{
    char *t;

    if (st->ari_period_s <= 0.0 || !g->period_from_frames || !(t = next_note(bn)))
        return;
    snprintf(t, BUSNOTE_LEN,
             "gyro %s: the ARI frames came every %.4g ms (median of the first %d), not the "
             "%.4g ms assumed (--speed): losses by receive time were judged by the frames' "
             "period",
             name, 1e3 * g->period_seen_s, STREAM_ARI_LEARN, 1e3 * st->ari_period_s);
}

/* The loss count against what the scene holds, and the end of run not seen. */
static void note_counts(const struct stream *st, const struct stream_gyro *g, const char *name,
                        uint64_t scene, uint64_t len, struct busnote *bn)
{
    char *t;

    if (len && g->lost > len && (t = next_note(bn)))
        snprintf(t, BUSNOTE_LEN,
                 "gyro %s: lost %llu is more than the scene holds (%llu samples): the loss count "
                 "is not a count of samples sent (a wrong --speed, or another sender's frames)",
                 name, (unsigned long long)g->lost, (unsigned long long)len);
    if (scene && !st->ended && g->frames < scene && (t = next_note(bn)))
        snprintf(t, BUSNOTE_LEN,
                 "gyro %s: end of run not seen, %llu short (%llu of the scene's %llu samples "
                 "received)",
                 name, (unsigned long long)(scene - g->frames), (unsigned long long)g->frames,
                 (unsigned long long)scene);
}

void busnote_collect(const struct stream *st, const char *const *names, uint64_t scene_samples,
                     uint64_t len, const char *extra, struct busnote *bn)
{
    char *t;

    bn->n = 0;
    if (st->ended && (st->end.stopped || (scene_samples && st->end.samples < scene_samples)) &&
        (t = next_note(bn)))
        snprintf(t, BUSNOTE_LEN, "the simulator was stopped: %llu of %llu samples%s",
                 (unsigned long long)st->end.samples, (unsigned long long)scene_samples,
                 st->end.stopped ? "" : " (the end-of-run count is short of the scene's)");
    for (size_t i = 0; i < st->ngyros; i++) {
        const struct stream_gyro *g = &st->g[i];
        note_counts(st, g, names[i], scene_samples, len, bn);
        if (g->ari)
            note_ari_period(st, g, names[i], bn);
    }
    if (extra && extra[0] && (t = next_note(bn)))
        snprintf(t, BUSNOTE_LEN, "%s", extra);
}
