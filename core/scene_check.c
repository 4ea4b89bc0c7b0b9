/*
 * scene_check.c - the whole-scene checks of a scene (see scene.h), run after the last line
 * once every key is known: rate or smpl_prd and the sample count, the host read rate,
 * the output formats (J1939, housekeeping, fd-batch), every id the scene sends, the
 * temperature ramps and the vibration frequencies. Each message names the line of the
 * key it is about (or of the section, or none).
 */
#include "core/scene_int.h"

#include "core/adis_limits.h"
#include "core/frame.h"
#include "core/readout.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>

#define MIN_SAMPLES 16.0
#define MAX_SAMPLES 1e9

static int check_timing(struct parse_state *st)
{
    struct scene *sc = st->sc;
    double n;

    if (!st->scene_line)
        return scene_fail_at(st, 0, "no [scene] section");
    if (!st->scene_key_line[SK_RATE] && !st->scene_key_line[SK_SMPL_PRD])
        return scene_fail_at(st, st->scene_line, "[scene]: rate or smpl_prd required");
    if (!st->scene_key_line[SK_DURATION])
        return scene_fail_at(st, st->scene_line, "[scene]: duration required");
    n = floor(sc->duration_s / sc->tau0_s + 0.5);
    if (!(n >= MIN_SAMPLES && n <= MAX_SAMPLES))
        return scene_fail_at(st, st->scene_key_line[SK_DURATION],
                             "duration: %g s at %g Hz gives %.4g samples; want %.0f..%.0f",
                             sc->duration_s, sc->rate_hz, n, MIN_SAMPLES, MAX_SAMPLES);
    sc->samples = (uint64_t)n;
    return 0;
}

/*
 * The host reads (readout.h): read_rate defaults to the internal rate; r = rate / read_rate
 * at most READOUT_MAX_RATIO, so that one read's sequence advance (floor(r) or ceil(r))
 * stays below 256 and a wrap is never mistaken for a normal read; reads within MAX_SAMPLES.
 */
static int check_read_rate(struct parse_state *st)
{
    struct scene *sc = st->sc;
    int line = st->scene_key_line[SK_READ_RATE];
    double r;

    if (!line)
        sc->read_rate_hz = sc->rate_hz;
    r = sc->rate_hz / sc->read_rate_hz;
    if (!(r <= READOUT_MAX_RATIO))
        return scene_fail_at(
            st, line,
            "read_rate: %g Hz reads the %g Hz device every %.4g samples; want at most "
            "%g (the 8-bit sequence counter must not wrap within one read), i.e. "
            "read_rate >= %g Hz",
            sc->read_rate_hz, sc->rate_hz, r, READOUT_MAX_RATIO, sc->rate_hz / READOUT_MAX_RATIO);
    sc->read_tau_s = 1.0 / sc->read_rate_hz;
    if (!((double)sc->samples / r <= MAX_SAMPLES))
        return scene_fail_at(st, line, "read_rate: %g Hz gives %.4g reads; want at most %.0f",
                             sc->read_rate_hz, (double)sc->samples / r, MAX_SAMPLES);
    sc->reads = readout_reads(sc->rate_hz, sc->read_rate_hz, sc->samples);
    return 0;
}

/* A temperature ramp must stay within TEMP_OUT up to the last sample (as sim/adis.c does it). */
static int check_temp_ramps(struct parse_state *st)
{
    const struct scene *sc = st->sc;

    for (size_t i = 0; i < sc->ngyros; i++) {
        const struct scene_gyro *g = &sc->gyro[i];
        double t_end = (double)(sc->samples - 1) * sc->tau0_s;
        double temp_end = g->temp_c + g->temp_slope_c_per_s * t_end;

        if (g->temp_slope_c_per_s == 0.0)
            continue;
        if (!(temp_end >= ADIS_TEMP_OUT_LO_C && temp_end <= ADIS_TEMP_OUT_HI_C))
            return scene_fail_at(
                st, st->gyro_key_line[i][GK_TEMP_SLOPE],
                "temperature_slope: [gyro %s] reaches %.1f degC at the last sample "
                "(t = %g s); want %.1f..%.1f degC (the TEMP_OUT range)",
                g->name, temp_end, t_end, ADIS_TEMP_OUT_LO_C, ADIS_TEMP_OUT_HI_C);
    }
    return 0;
}

/* V's frequency below Nyquist: a sampled sinusoid above it is its alias (model.h). */
static int check_vibration(struct parse_state *st)
{
    const struct scene *sc = st->sc;

    for (size_t i = 0; i < sc->ngyros; i++) {
        const struct scene_gyro *g = &sc->gyro[i];

        /* the record's rate: the reads when the host reads slower than the device */
        double f = sc->read_rate_hz < sc->rate_hz ? sc->read_rate_hz : sc->rate_hz;
        if ((g->terms & TERM_BIT(TERM_V)) && !(g->shape.vib_hz < 0.5 * f))
            return scene_fail_at(
                st, st->gyro_key_line[i][GK_V],
                "V: %g Hz of [gyro %s] is not below the Nyquist frequency %g Hz (%s "
                "%g Hz): it would alias",
                g->shape.vib_hz, g->name, 0.5 * f, f < sc->rate_hz ? "read_rate" : "rate", f);
    }
    return 0;
}

/* Every id a scene sends, with what sends it (for messages). */
struct wire_id {
    uint32_t id; /* FRAME_ID_EXT | 29-bit id, or an 11-bit id */
    const char *what;
    const char *gyro; /* NULL: the scene's end_id */
    int line;
};

static int fail_id_range(struct parse_state *st, int line, const char *key,
                         const struct scene_gyro *g, uint32_t id)
{
    return scene_fail_at(st, line,
                         "%s: 0x%X of [gyro %s] does not fit 11 bits (<= 0x7FF); write "
                         "id_format = extended for a 29-bit id",
                         key, (unsigned)id, g->name);
}

/* A gyro's raw and housekeeping ids into @w (*@n of them), checked for their id format. */
static int gyro_wire_ids(struct parse_state *st, size_t i, struct wire_id *w, size_t *n)
{
    const struct scene_gyro *g = &st->sc->gyro[i];
    const int *kl = st->gyro_key_line[i];
    int line = kl[GK_CAN_ID] ? kl[GK_CAN_ID] : g->line;
    int hline = kl[GK_HOUSEKEEPING_ID] ? kl[GK_HOUSEKEEPING_ID] : line;

    if (!g->extended && g->can_id > FRAME_SFF_MAX)
        return fail_id_range(st, line, "can_id", g, g->can_id);
    w[(*n)++] = (struct wire_id){scene_gyro_id(g), "can_id", g->name, line};
    if (!g->has_housekeeping)
        return 0;
    if (!g->extended && g->housekeeping_id > FRAME_SFF_MAX)
        return fail_id_range(st, hline, "housekeeping_id", g, g->housekeeping_id);
    w[(*n)++] = (struct wire_id){scene_gyro_housekeeping_id(g), "housekeeping_id", g->name, hline};
    return 0;
}

/* No two frames of the scene on one id: raw, housekeeping, end-of-run and ARI ids. */
static int check_ids(struct parse_state *st)
{
    const struct scene *sc = st->sc;
    struct wire_id w[2 * SCENE_MAX_GYROS + 1];
    size_t n = 0;

    if (sc->ngyros == 0)
        return scene_fail_at(st, 0, "no [gyro NAME] section");
    w[n++] = (struct wire_id){sc->end_id, "end_id", NULL, st->scene_key_line[SK_END_ID]};
    for (size_t i = 0; i < sc->ngyros; i++) {
        const struct scene_gyro *g = &sc->gyro[i];
        if (g->format != SCENE_FMT_J1939 && gyro_wire_ids(st, i, w, &n))
            return -EINVAL;
    }
    for (size_t a = 1; a < n; a++)
        for (size_t b = 0; b < a; b++) {
            if (w[a].id != w[b].id)
                continue;
            if (!w[b].gyro)
                return scene_fail_at(st, w[a].line, "%s: 0x%03X of [gyro %s] equals end_id",
                                     w[a].what, (unsigned)w[a].id, w[a].gyro);
            return scene_fail_at(
                st, w[a].line, "%s: 0x%03X of [gyro %s] is already used by [gyro %s] (its %s)",
                w[a].what, (unsigned)(w[a].id & ~FRAME_ID_EXT), w[a].gyro, w[b].gyro, w[b].what);
        }
    for (size_t a = 1; a < n; a++)
        for (size_t i = 0; i < sc->ngyros; i++) {
            const struct scene_gyro *g = &sc->gyro[i];
            if (g->format == SCENE_FMT_J1939 && scene_gyro_id(g) == w[a].id)
                return scene_fail_at(
                    st, w[a].line, "%s: 0x%08X of [gyro %s] is the J1939 ARI id of [gyro %s]",
                    w[a].what, (unsigned)(w[a].id & ~FRAME_ID_EXT), w[a].gyro, g->name);
        }
    return 0;
}

/* The j1939_* keys of gyro @i given without format = j1939: the line of the first, or 0. */
static int stray_j1939_key(const struct parse_state *st, size_t i)
{
    static const enum gyro_key keys[] = {GK_J1939_AXIS, GK_J1939_SA, GK_J1939_PRIORITY};
    for (size_t j = 0; j < sizeof keys / sizeof keys[0]; j++)
        if (st->gyro_key_line[i][keys[j]])
            return st->gyro_key_line[i][keys[j]];
    return 0;
}

/* A raw gyro's housekeeping keys: the id only with a rate, the rate at most read_rate. */
static int check_housekeeping(struct parse_state *st, size_t i)
{
    const struct scene_gyro *g = &st->sc->gyro[i];
    const int *kl = st->gyro_key_line[i];

    if (kl[GK_BATCH] && g->format != SCENE_FMT_FD_BATCH)
        return scene_fail_at(st, kl[GK_BATCH], "batch: [gyro %s] needs format = fd-batch", g->name);
    if (g->format == SCENE_FMT_FD_BATCH && kl[GK_HOUSEKEEPING])
        return scene_fail_at(st, kl[GK_HOUSEKEEPING],
                             "housekeeping: [gyro %s] has format = fd-batch (raw format only)",
                             g->name);
    if (g->format == SCENE_FMT_FD_BATCH && st->sc->read_rate_hz != st->sc->rate_hz)
        return scene_fail_at(st, st->scene_key_line[SK_READ_RATE],
                             "read_rate: [gyro %s] has format = fd-batch, whose frames carry every "
                             "internal sample: leave read_rate out",
                             g->name);
    if (kl[GK_HOUSEKEEPING_ID] && !g->has_housekeeping)
        return scene_fail_at(
            st, kl[GK_HOUSEKEEPING_ID],
            "housekeeping_id: [gyro %s] has no housekeeping rate (housekeeping = 1 Hz)", g->name);
    if (g->has_housekeeping && g->housekeeping_hz > st->sc->read_rate_hz)
        return scene_fail_at(st, kl[GK_HOUSEKEEPING],
                             "housekeeping: %g Hz for [gyro %s] is above the read rate %g Hz (one "
                             "housekeeping frame per read at most)",
                             g->housekeeping_hz, g->name, st->sc->read_rate_hz);
    return 0;
}

/* format = j1939: an axis, no can_id, one gyro per SA and axis, one priority per SA. */
static int check_formats(struct parse_state *st)
{
    const struct scene *sc = st->sc;

    for (size_t i = 0; i < sc->ngyros; i++) {
        const struct scene_gyro *g = &sc->gyro[i];
        const int *kl = st->gyro_key_line[i];
        int stray = stray_j1939_key(st, i);
        if (g->format != SCENE_FMT_J1939) {
            if (stray)
                return scene_fail_at(st, stray, "[gyro %s]: j1939_* keys need format = j1939",
                                     g->name);
            if (check_housekeeping(st, i))
                return -EINVAL;
            continue;
        }
        for (int k = GK_ID_FORMAT; k <= GK_BATCH; k++)
            if (kl[k] && k != GK_SUPPLY && k != GK_AUX_ADC) /* those set STATUS: FOM */
                return scene_fail_at(st, kl[k],
                                     "%s: [gyro %s] has format = j1939 (raw format only)",
                                     scene_gyro_key_name((enum gyro_key)k), g->name);
        if (kl[GK_CAN_ID])
            return scene_fail_at(
                st, kl[GK_CAN_ID],
                "can_id: [gyro %s] has format = j1939, whose id is j1939_priority << 26 "
                "| 61482 << 8 | j1939_sa; leave can_id out",
                g->name);
        if (!kl[GK_J1939_AXIS])
            return scene_fail_at(st, kl[GK_FORMAT],
                                 "[gyro %s]: format = j1939 needs j1939_axis "
                                 "(pitch, roll or yaw)",
                                 g->name);
        for (size_t j = 0; j < i; j++) {
            const struct scene_gyro *o = &sc->gyro[j];
            if (o->format != SCENE_FMT_J1939 || o->j1939_sa != g->j1939_sa)
                continue;
            if (o->j1939_axis == g->j1939_axis)
                return scene_fail_at(st, kl[GK_J1939_AXIS],
                                     "j1939_axis: [gyro %s] and [gyro %s] both send this axis from "
                                     "j1939_sa 0x%02X",
                                     g->name, o->name, g->j1939_sa);
            if (o->j1939_priority != g->j1939_priority)
                return scene_fail_at(st, kl[GK_J1939_PRIORITY] ? kl[GK_J1939_PRIORITY] : g->line,
                                     "j1939_priority: %u for [gyro %s] but %u for [gyro %s], which "
                                     "shares its ARI message (j1939_sa 0x%02X)",
                                     g->j1939_priority, g->name, o->j1939_priority, o->name,
                                     g->j1939_sa);
        }
    }
    return 0;
}

int scene_check(struct parse_state *st)
{
    if (check_timing(st) || check_read_rate(st) || check_formats(st) || check_ids(st) ||
        check_temp_ramps(st))
        return -EINVAL;
    return check_vibration(st);
}
