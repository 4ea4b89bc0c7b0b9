/*
 * busnote.c - a stream's counters in words (busnote.h).
 */
#include "analysis/busnote.h"

#include <linux/can.h>
#include <math.h>

#include "core/j1939.h"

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

/* The wire format gyro @g's frames should carry, for a message. */
static const char *format_name(const struct stream_gyro *g)
{
    return g->ari ? "J1939 ARI" : g->batch ? "fd-batch" : "raw-mirror";
}

int busnote_format_text(const struct stream_gyro *g, char *buf, size_t n)
{
    uint64_t failed = g->crc_errors + g->bad_frames;
    int digits = id_digits(g->can_id);
    unsigned id = (unsigned)(g->can_id & CAN_EFF_MASK);

    /* an ARI's bad_frames also counts valid frames whose reading is "not available" */
    if (failed < BUSNOTE_FORMAT_MIN || (g->ari ? g->frames > 0 : failed <= g->frames))
        return 0;
    if (g->ari)
        snprintf(buf, n,
                 "0x%0*X does not carry the J1939 ARI format: %llu frames of another length "
                 "than 8, none valid",
                 digits, id, (unsigned long long)g->bad_frames);
    else
        snprintf(buf, n,
                 "0x%0*X does not carry the %s format: %llu of its %llu frames failed the CRC "
                 "(%llu) or the layout (%llu: length, fields)%s",
                 digits, id, format_name(g), (unsigned long long)failed,
                 (unsigned long long)(failed + g->frames), (unsigned long long)g->crc_errors,
                 (unsigned long long)g->bad_frames,
                 g->frames ? " (two senders on one id?)"
                           : " (another device on this id, or the wrong can_id or format?)");
    return 1;
}

/* When foreign id @x is gyro @g's, in CAN FD frames, and @g sends classic raw frames. */
static bool fd_text(const struct stream_foreign *x, const struct stream_gyro *g, char *buf,
                    size_t n)
{
    if (!x->fd || g->can_id != x->id || g->batch || g->ari)
        return false;
    snprintf(buf, n,
             "%llu CAN FD frames on its id 0x%0*X, where the scene expects classic raw-mirror "
             "frames: format = fd-batch?",
             (unsigned long long)x->frames, id_digits(x->id), (unsigned)(x->id & CAN_EFF_MASK));
    return true;
}

/* CAN FD frames on the id of a gyro that sends classic frames: format = fd-batch? */
static void note_fd_on_gyro(const struct stream *st, const char *const *names, struct busnote *bn)
{
    char why[BUSNOTE_LEN - 16], *t;

    for (size_t k = 0; k < st->nforeign_ids; k++)
        for (size_t i = 0; i < st->ngyros; i++)
            if (fd_text(&st->foreign_ids[k], &st->g[i], why, sizeof why) && (t = next_note(bn)))
                snprintf(t, BUSNOTE_LEN, "gyro %s: %s", names[i], why);
}

/* Whether @id is an ARI id (PGN 61482); its source address in *@sa. */
static bool ari_sa(uint32_t id, unsigned *sa)
{
    struct j1939_idf f;

    if (!(id & CAN_EFF_FLAG) || j1939_id_parse(id & CAN_EFF_MASK, &f) || f.pgn != J1939_PGN_ARI)
        return false;
    *sa = f.sa;
    return true;
}

/* When foreign id @x carries ARI frames, more than @frames: "set j1939_sa = 0x81?". */
static bool ari_sa_text(const struct stream_foreign *x, uint64_t frames, char *buf, size_t n)
{
    unsigned sa;

    if (!ari_sa(x->id, &sa) || x->frames <= frames)
        return false;
    snprintf(buf, n,
             "ARI frames seen from source address 0x%02X (%llu frames, id 0x%08X): set "
             "j1939_sa = 0x%02X?",
             sa, (unsigned long long)x->frames, (unsigned)(x->id & CAN_EFF_MASK), sa);
    return true;
}

/* ARI frames from a source address none of the scene's gyros has, while one of them got
 * fewer frames than that address sent: the scene's j1939_sa is likely wrong. */
static void note_ari_sa(const struct stream *st, struct busnote *bn)
{
    uint64_t fewest = UINT64_MAX;
    char *t;

    for (size_t i = 0; i < st->ngyros; i++)
        if (st->g[i].ari && st->g[i].frames < fewest)
            fewest = st->g[i].frames;
    for (size_t k = 0; fewest != UINT64_MAX && k < st->nforeign_ids; k++)
        if ((t = next_note(bn)) && !ari_sa_text(&st->foreign_ids[k], fewest, t, BUSNOTE_LEN))
            bn->n--;
}

int busnote_gyro_hint(const struct stream *st, size_t i, char *buf, size_t n)
{
    const struct stream_gyro *g = &st->g[i];

    if (busnote_format_text(g, buf, n))
        return 1;
    for (size_t k = 0; k < st->nforeign_ids; k++)
        if ((g->ari && ari_sa_text(&st->foreign_ids[k], g->frames, buf, n)) ||
            fd_text(&st->foreign_ids[k], g, buf, n))
            return 1;
    return 0;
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
        if ((t = next_note(bn)) && !busnote_format_text(g, t, BUSNOTE_LEN))
            bn->n--;
    }
    note_fd_on_gyro(st, names, bn);
    note_ari_sa(st, bn);
    if (extra && extra[0] && (t = next_note(bn)))
        snprintf(t, BUSNOTE_LEN, "%s", extra);
}
