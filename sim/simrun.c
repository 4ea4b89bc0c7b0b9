/*
 * simrun.c - a scene's gyros stepped into frames (simrun.h).
 */
#include "sim/simrun.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/adis.h"
#include "core/j1939.h"
#include "sim/noise.h"
#include "sim/profile.h"
#include "core/readout.h"

struct simrun_gyro {
    struct noise *noise;
    struct adis *dev;
    struct profile *profile;
    double block[SIMRUN_BLOCK];
    double *parts[TERM_COUNT]; /* per-term blocks, truth runs only */
    size_t used;               /* samples of block consumed; SIMRUN_BLOCK = empty */
    struct simrun_truth last;
    struct frame_raw cur;     /* the device's output registers after the last internal sample */
    struct frame_batch batch; /* format = fd-batch: the samples of the frame being filled */
    uint64_t saturated;       /* internal samples over range (STATUS over-range bit) */
};

struct simrun {
    const struct scene *sc;
    uint64_t index; /* internal samples stepped */
    uint64_t reads; /* host reads made (frames per gyro) */
    bool fresh;     /* the last read returned a new internal sample */
    bool truth;
    struct simrun_gyro g[SCENE_MAX_GYROS];
    size_t nari; /* J1939 ARI messages (scene_ari_messages()) */
    struct scene_ari ari[SCENE_MAX_GYROS];
};

static int parts_init(struct simrun_gyro *g)
{
    for (int t = 0; t < TERM_COUNT; t++) {
        g->parts[t] = calloc(SIMRUN_BLOCK, sizeof *g->parts[t]);
        if (!g->parts[t])
            return -ENOMEM;
    }
    return 0;
}

static int profile_init(struct simrun_gyro *g, const struct scene *sc, unsigned i, char *err,
                        size_t errsz)
{
    const struct scene_gyro *sg = &sc->gyro[i];
    char msg[PROFILE_ERR_MAX];
    int rc = profile_parse(sg->profile, sc->base_dir, &g->profile, msg, sizeof msg);

    if (rc && err)
        snprintf(err, errsz, "%s:%d: profile = '%s': %s", sc->origin[0] ? sc->origin : "scene",
                 sg->profile_line, sg->profile, msg);
    return rc;
}

static int gyro_init(struct simrun_gyro *g, const struct scene *sc, unsigned i, uint64_t seed)
{
    const struct scene_gyro *sg = &sc->gyro[i];
    struct noise_params np = {
        .tau0_s = sc->tau0_s,
        .record_samples = sc->samples,
        .terms = sg->terms,
        .has_bias = sg->has_bias,
        .bias_dps = sg->bias_dps,
        .b_generator = sg->b_generator == SCENE_B_KASDIN ? NOISE_B_KASDIN : NOISE_B_GM,
        .shape = sg->shape,
    };
    struct adis_config ac = {
        .range_code = sg->range_code,
        .sat_counts = sg->sat_counts,
        .filter_m = sg->filter_m,
        .temp_c = sg->temp_c,
        .temp_slope_c_per_s = sg->temp_slope_c_per_s,
        .tau0_s = sc->tau0_s,
        .tempco_dps_per_c = sg->tempco_dps_per_c,
        .scale_error = sg->scale_error,
        .asymmetry = sg->asymmetry,
        .nonlinearity = sg->nonlinearity,
        .has_gyro_scale = true,
        .gyro_scale = sg->gyro_scale,
        .gyro_off = sg->gyro_off,
        .has_supply = true,
        .supply_v = sg->supply_v,
        .aux_adc_v = sg->aux_adc_v,
        .alarm_dps = {sg->alarm_dps[0], sg->alarm_dps[1]},
    };

    memcpy(np.coef, sg->coef, sizeof np.coef);
    g->noise = noise_create(&np, seed, i);
    if (!g->noise)
        return -errno;
    g->dev = adis_create(&ac);
    if (!g->dev)
        return -errno;
    g->used = SIMRUN_BLOCK;
    return 0;
}

struct simrun *simrun_create(const struct scene *sc, uint64_t seed, bool truth, char *errmsg,
                             size_t errsz)
{
    struct simrun *r;
    int err = 0;

    if (errmsg && errsz)
        errmsg[0] = '\0';
    if (!sc || sc->ngyros == 0 || sc->ngyros > SCENE_MAX_GYROS) {
        errno = EINVAL;
        return NULL;
    }
    r = calloc(1, sizeof *r);
    if (!r)
        return NULL;
    r->sc = sc;
    r->truth = truth;
    r->nari = scene_ari_messages(sc, r->ari);
    for (unsigned i = 0; i < sc->ngyros && !err; i++) {
        err = gyro_init(&r->g[i], sc, i, seed);
        if (!err)
            err = profile_init(&r->g[i], sc, i, errmsg, errsz);
        if (!err && truth)
            err = parts_init(&r->g[i]);
    }
    if (err) {
        simrun_destroy(r);
        errno = -err;
        return NULL;
    }
    return r;
}

void simrun_destroy(struct simrun *r)
{
    if (!r)
        return;
    for (size_t i = 0; i < SCENE_MAX_GYROS; i++) {
        noise_destroy(r->g[i].noise);
        adis_destroy(r->g[i].dev);
        profile_destroy(r->g[i].profile);
        for (int t = 0; t < TERM_COUNT; t++)
            free(r->g[i].parts[t]);
    }
    free(r);
}

static void keep_truth(struct simrun_gyro *g, const struct scene_gyro *sg, double true_dps,
                       double input)
{
    g->last.true_dps = true_dps;
    g->last.bias_dps = sg->has_bias ? sg->bias_dps : 0.0;
    for (int t = 0; t < TERM_COUNT; t++)
        g->last.part[t] = g->parts[t][g->used];
    g->last.input_dps = input;
}

/* One internal sample of every gyro: the device stepped, its frame kept in g->cur. */
static void sample_step(struct simrun *r)
{
    for (size_t i = 0; i < r->sc->ngyros; i++) {
        struct simrun_gyro *g = &r->g[i];
        if (g->used == SIMRUN_BLOCK) {
            noise_fill_parts(g->noise, g->block, r->truth ? g->parts : NULL, SIMRUN_BLOCK);
            g->used = 0;
        }
        double true_dps = profile_sample(g->profile, r->index, r->sc->tau0_s);
        double input = true_dps + g->block[g->used];
        if (r->truth)
            keep_truth(g, &r->sc->gyro[i], true_dps, input);
        g->used++;
        adis_step(g->dev, input, &g->cur);
        g->saturated += (g->cur.status & FRAME_ST_OVER_RANGE) != 0;
        g->last.counts = frame_gyro_counts(g->cur.gyro_out);
    }
    r->index++;
}

/*
 * The next host read (readout.h): the internal samples up to K(j) are stepped, and the
 * frame carries the newest; ND is cleared in both words when the read returns the sample
 * the previous read returned (no internal sample stepped in between).
 */
int simrun_step(struct simrun *r, uint8_t out[][FRAME_DLC], struct frame_raw *raw)
{
    const struct scene *sc = r->sc;
    uint64_t reads = sc->reads ? sc->reads : sc->samples;
    double read_hz = sc->read_rate_hz > 0.0 ? sc->read_rate_hz : sc->rate_hz;

    if (r->reads >= reads)
        return -ENODATA;
    uint64_t k = readout_sample(sc->rate_hz, read_hz, r->reads);
    bool fresh = r->index <= k;
    r->fresh = fresh;
    while (r->index <= k)
        sample_step(r);
    for (size_t i = 0; i < sc->ngyros; i++) {
        struct frame_raw f = r->g[i].cur;
        if (!fresh) {
            f.gyro_out &= (uint16_t)~FRAME_WORD_ND;
            f.temp_out &= (uint16_t)~FRAME_WORD_ND;
        }
        /* The scene validated every id and field, so encoding cannot fail. */
        (void)frame_raw_encode(scene_gyro_id(&sc->gyro[i]), &f, out[i]);
        if (raw)
            raw[i] = f;
    }
    r->reads++;
    return 0;
}

int simrun_truth(const struct simrun *r, size_t i, struct simrun_truth *t)
{
    if (!r || !t || i >= r->sc->ngyros)
        return -EINVAL;
    *t = r->g[i].last;
    return 0;
}

uint64_t simrun_index(const struct simrun *r)
{
    return r->index;
}

uint64_t simrun_reads(const struct simrun *r)
{
    return r->reads;
}

double simrun_ari_latency_ms(unsigned filter_m, double tau0_s)
{
    return 1e3 * (double)(1u << filter_m) * tau0_s;
}

/* FOM of a device sample: 2 over range, 1 EA for another reason, else 0. */
static uint8_t ari_fom(const struct frame_raw *f)
{
    if (f->status & FRAME_ST_OVER_RANGE)
        return J1939_FOM_ERROR;
    return (f->gyro_out & FRAME_WORD_EA) ? J1939_FOM_DEGRADED : J1939_FOM_OK;
}

/* ARI message @m of the sample whose device fields are @raw. */
static void ari_frame(const struct simrun *r, const struct scene_ari *m,
                      const struct frame_raw *raw, struct simrun_frame *fr)
{
    struct j1939_ari a = {.latency_ms = 0.0};

    for (int ax = 0; ax < 3; ax++) {
        int i = m->gyro[ax];
        if (i < 0) {
            a.fom[ax] = J1939_FOM_NA;
            continue;
        }
        const struct scene_gyro *sg = &r->sc->gyro[i];
        double lat = simrun_ari_latency_ms(sg->filter_m, r->sc->tau0_s);
        a.has[ax] = true;
        a.rate_dps[ax] = frame_gyro_counts(raw[i].gyro_out) * sg->lsb_dps;
        a.fom[ax] = ari_fom(&raw[i]);
        if (lat > a.latency_ms)
            a.latency_ms = lat;
    }
    *fr = (struct simrun_frame){
        .id = j1939_id(m->priority, J1939_PGN_ARI, m->sa), .extended = true, .len = J1939_DLC};
    (void)j1939_ari_encode(&a, fr->data); /* rates finite, FOMs 0..2: cannot fail */
}

/* The read just made is one of gyro @g's housekeeping reads 0, P, 2P, ... (scene.h). */
static bool hk_due(const struct simrun *r, const struct scene_gyro *g)
{
    uint64_t p = scene_housekeeping_period(r->sc, g);

    return p && (r->reads - 1) % p == 0;
}

/* Gyro @i's housekeeping frame after the read just made. */
static void hk_frame(const struct simrun *r, size_t i, struct simrun_frame *fr)
{
    const struct scene_gyro *g = &r->sc->gyro[i];
    uint32_t id = scene_gyro_housekeeping_id(g);
    struct frame_hk h;

    (void)adis_housekeeping(r->g[i].dev, r->fresh, &h);
    *fr =
        (struct simrun_frame){.id = id & ~FRAME_ID_EXT, .extended = g->extended, .len = FRAME_DLC};
    (void)frame_hk_encode(id, &h, fr->data); /* valid id, 12-bit words: cannot fail */
}

/* Gyro @i's sample @f into its batch; true when the batch is to be sent now. */
static bool batch_add(struct simrun *r, size_t i, const struct frame_raw *f)
{
    struct frame_batch *b = &r->g[i].batch;
    uint64_t reads = r->sc->reads ? r->sc->reads : r->sc->samples;

    if (b->count == 0) {
        *b = (struct frame_batch){
            .seq = f->seq, .range_code = f->range_code, .filter_m = f->filter_m};
    }
    b->status |= f->status;
    if (f->status & FRAME_ST_OVER_RANGE)
        b->over_mask |= 1u << b->count;
    b->gyro_out[b->count++] = f->gyro_out;
    b->temp_out = f->temp_out;
    return b->count == r->sc->gyro[i].batch || r->reads == reads;
}

/* Gyro @i's full (or last) batch as a CAN FD frame; the batch is emptied. */
static void batch_frame(struct simrun *r, size_t i, struct simrun_frame *fr)
{
    const struct scene_gyro *g = &r->sc->gyro[i];

    *fr = (struct simrun_frame){.id = g->can_id, .extended = g->extended, .fd = true};
    /* a valid id and the device's fields: cannot fail */
    fr->len = (uint8_t)frame_batch_encode(scene_gyro_id(g), &r->g[i].batch, fr->data);
    r->g[i].batch.count = 0;
}

int simrun_step_frames(struct simrun *r, struct simrun_frame *fr, size_t *n,
                       struct frame_raw *raw_out)
{
    uint8_t out[SCENE_MAX_GYROS][FRAME_DLC];
    struct frame_raw local[SCENE_MAX_GYROS], *raw = raw_out ? raw_out : local;
    int err = simrun_step(r, out, raw);

    *n = 0;
    if (err)
        return err;
    for (size_t i = 0; i < r->sc->ngyros; i++) {
        if (r->sc->gyro[i].format != SCENE_FMT_RAW)
            continue;
        fr[*n] = (struct simrun_frame){
            .id = r->sc->gyro[i].can_id, .extended = r->sc->gyro[i].extended, .len = FRAME_DLC};
        memcpy(fr[*n].data, out[i], FRAME_DLC);
        (*n)++;
        if (hk_due(r, &r->sc->gyro[i]))
            hk_frame(r, i, &fr[(*n)++]);
    }
    for (size_t i = 0; i < r->sc->ngyros; i++)
        if (r->sc->gyro[i].format == SCENE_FMT_FD_BATCH && batch_add(r, i, &raw[i]))
            batch_frame(r, i, &fr[(*n)++]);
    for (size_t k = 0; k < r->nari; k++)
        ari_frame(r, &r->ari[k], raw, &fr[(*n)++]);
    return 0;
}

void simrun_end_frame(const struct simrun *r, uint8_t out[FRAME_DLC])
{
    struct frame_end e = {
        .ngyros = (uint8_t)r->sc->ngyros,
        .samples = r->reads > UINT32_MAX ? UINT32_MAX : (uint32_t)r->reads, /* reads */
        .stopped = r->reads < r->sc->reads, /* stopped before the scene's end */
    };
    (void)frame_end_encode(r->sc->end_id, &e, out);
}

int simrun_forecast(const struct simrun *r, size_t i, struct simrun_forecast *fc)
{
    if (!r || !fc || i >= r->sc->ngyros)
        return 0;
    const struct scene_gyro *sg = &r->sc->gyro[i];
    uint64_t n = r->sc->samples, step = n > SIMRUN_FORECAST_MAX ? n / SIMRUN_FORECAST_MAX : 1;
    double tau0 = r->sc->tau0_s, bias = sg->has_bias ? sg->bias_dps : 0.0;
    double ramp = (sg->terms & TERM_BIT(TERM_R)) ? sg->coef[TERM_R] * tau0 : 0.0;
    uint64_t seen = 0, beyond = 0;

    fc->range_dps = sg->sat_counts * sg->lsb_dps;
    for (uint64_t k = 0; k < n; k += step, seen++) {
        double v = bias + ramp * (double)k + profile_sample(r->g[i].profile, k, tau0);
        if (!(fabs(v) > fc->range_dps))
            continue;
        if (beyond++ == 0) {
            fc->first_s = (double)k * tau0;
            fc->rate_dps = v;
        }
    }
    fc->share = seen ? (double)beyond / (double)seen : 0.0;
    return beyond > 0;
}

uint64_t simrun_saturated(const struct simrun *r, size_t i)
{
    return r && i < r->sc->ngyros ? r->g[i].saturated : 0;
}
