/*
 * adis.c - ADIS16250 device model (see adis.h): scale-factor error, asymmetry,
 * nonlinearity and temperature drift, SENS_AVG filter, GYRO_SCALE and GYRO_OFF, rounding
 * to counts, saturation, STATUS/EA/ND flags, TEMP_OUT and the sequence counter.
 *
 * The SENS_AVG filter is two cascaded moving averages of L = 2^M taps at the internal
 * rate. Each stage keeps a ring buffer of its last L inputs and their running sum in
 * double: sum += x_new - x_old per sample (a constant input then changes nothing, so the
 * filter of a constant is the constant exactly), and every time the ring wraps (every L
 * samples) the sum is recomputed from the ring by pairwise summation. The resync bounds
 * the round-off drift of the running sum to one ring's worth and lets the filter recover
 * from a non-finite input (inf - inf = NaN would otherwise stay in the sum forever) once
 * that input has left both windows. Pairwise summation of 2^M equal values is exact, and
 * dividing by L = 2^M is exact, so M = 0 passes the input through unchanged.
 *
 * Start-up: on the first sample both rings are filled with that first value, as if the
 * input had been constant before the run; there is no start-up transient (no dip from
 * an empty window).
 *
 * The optional error model runs only where its setting is not neutral (adis_step()), so
 * a device without it computes exactly what it computed before it existed.
 *
 * Reference: Analog Devices ADIS16250 data sheet (GYRO_OUT, TEMP_OUT, SENS_AVG, STATUS,
 * GYRO_SCALE, GYRO_OFF; nonlinearity specified against the best-fit straight line).
 */
#include "sim/adis.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>

/* One moving-average stage of len = 2^M taps. */
struct boxcar {
    double *ring;
    double sum;
    size_t len;
    size_t pos;
};

struct adis {
    struct adis_config cfg;
    double lsb;
    double fs_dps; /* full scale, for the nonlinearity */
    struct boxcar stage[2];
    bool primed;     /* rings filled with the first sample */
    int temp_counts; /* TEMP_OUT data (constant unless the temperature ramps) */
    uint64_t k;      /* samples stepped so far: the index of the next one */
    uint8_t seq;
    uint8_t supply_status; /* STATUS supply bits of the configured supply */
    int64_t count_sum;     /* sum of the GYRO_OUT counts output so far (ANGL_OUT) */
    uint8_t last_seq;      /* counter of the last sample output */
    bool last_ea;          /* its EA */
};

/* Pairwise sum of v[0..n-1], n a power of two; exact for n equal values. */
static double pairwise_sum(const double *v, size_t n)
{
    if (n == 1)
        return v[0];
    return pairwise_sum(v, n / 2) + pairwise_sum(v + n / 2, n / 2);
}

/* Fill the ring with x (the start-up state). */
static void boxcar_prime(struct boxcar *b, double x)
{
    for (size_t i = 0; i < b->len; i++)
        b->ring[i] = x;
    b->sum = pairwise_sum(b->ring, b->len);
    b->pos = 0;
}

/* Push x, return the mean of the last len inputs. */
static double boxcar_push(struct boxcar *b, double x)
{
    double old = b->ring[b->pos];

    b->ring[b->pos] = x;
    if (x != old) /* also keeps a constant +-inf input from turning into inf - inf */
        b->sum += x - old;
    if (++b->pos == b->len) {
        b->pos = 0;
        b->sum = pairwise_sum(b->ring, b->len);
    }
    return b->sum / (double)b->len;
}

/* TEMP_OUT counts for a temperature: nearest, clamped to 12-bit two's complement. */
static int temp_counts(double temp_c)
{
    double v = (temp_c - FRAME_TEMP_ZERO_C) / FRAME_TEMP_LSB_C;

    if (v < (double)ADIS_TEMP_OUT_MIN)
        v = (double)ADIS_TEMP_OUT_MIN;
    if (v > (double)ADIS_TEMP_OUT_MAX)
        v = (double)ADIS_TEMP_OUT_MAX;
    return (int)nearbyint(v);
}

/* The optional error model: finite values within the limits of core/adis_limits.h. */
static bool errors_ok(const struct adis_config *cfg)
{
    if (!isfinite(cfg->temp_slope_c_per_s) || !isfinite(cfg->tau0_s) || cfg->tau0_s < 0.0)
        return false;
    if (cfg->temp_slope_c_per_s != 0.0 && !(cfg->tau0_s > 0.0))
        return false;
    if (!(fabs(cfg->tempco_dps_per_c) < ADIS_TEMPCO_MAX))
        return false;
    if (!(fabs(cfg->scale_error) < ADIS_SCALE_ERROR_MAX) ||
        !(fabs(cfg->asymmetry) < ADIS_ASYMMETRY_MAX))
        return false;
    if (!(cfg->nonlinearity >= 0.0 && cfg->nonlinearity <= ADIS_NONLINEARITY_MAX))
        return false;
    if (cfg->has_gyro_scale && cfg->gyro_scale > ADIS_GYRO_SCALE_MAX)
        return false;
    if (cfg->has_supply && !(cfg->supply_v >= 0.0 && cfg->supply_v <= ADIS_SUPPLY_MAX_V))
        return false;
    if (!(cfg->aux_adc_v >= 0.0 && cfg->aux_adc_v <= ADIS_AUX_MAX_V))
        return false;
    return cfg->gyro_off >= ADIS_GYRO_OFF_MIN && cfg->gyro_off <= ADIS_GYRO_OFF_MAX;
}

static bool config_ok(const struct adis_config *cfg)
{
    return cfg && frame_range_lsb(cfg->range_code) > 0.0 && cfg->sat_counts >= 1 &&
           cfg->sat_counts <= ADIS_SAT_MAX && cfg->filter_m <= ADIS_FILTER_M_MAX &&
           isfinite(cfg->temp_c) && errors_ok(cfg);
}

struct adis *adis_create(const struct adis_config *cfg)
{
    struct adis *d;
    size_t len;

    if (!config_ok(cfg)) {
        errno = EINVAL;
        return NULL;
    }
    len = (size_t)1 << cfg->filter_m;
    d = calloc(1, sizeof *d);
    if (d)
        d->stage[0].ring = calloc(2 * len, sizeof(double));
    if (!d || !d->stage[0].ring) {
        free(d);
        errno = ENOMEM;
        return NULL;
    }
    d->stage[1].ring = d->stage[0].ring + len;
    d->stage[0].len = d->stage[1].len = len;
    d->cfg = *cfg;
    d->lsb = frame_range_lsb(cfg->range_code);
    d->fs_dps = frame_range_dps(cfg->range_code);
    d->temp_counts = temp_counts(cfg->temp_c);
    if (cfg->has_supply && cfg->supply_v < FRAME_SUPPLY_LOW_V)
        d->supply_status = FRAME_ST_SUPPLY_LOW;
    if (cfg->has_supply && cfg->supply_v > FRAME_SUPPLY_HIGH_V)
        d->supply_status = FRAME_ST_SUPPLY_HIGH;
    return d;
}

void adis_destroy(struct adis *d)
{
    if (!d)
        return;
    free(d->stage[0].ring);
    free(d);
}

double adis_lsb(const struct adis *d)
{
    return d ? d->lsb : 0.0;
}

int adis_quantize(double rate_dps, double lsb, int sat_counts, int *over_range)
{
    int sat = sat_counts < 0 ? 0 : sat_counts > ADIS_SAT_MAX ? ADIS_SAT_MAX : sat_counts;
    double lim = (double)sat + 1.0;
    double v = rate_dps / lsb;
    int counts, over = 0;

    if (!(v <= lim)) /* above, +inf or NaN */
        v = lim;
    else if (v < -lim)
        v = -lim;
    counts = (int)nearbyint(v);
    if (counts > sat) {
        counts = sat;
        over = 1;
    } else if (counts < -sat) {
        counts = -sat;
        over = 1;
    }
    if (over_range)
        *over_range = over;
    return counts;
}

/* The nonlinearity shape c(x) = 4x^3 - 3x (Chebyshev T3), held at +-1 beyond +-FS. */
static double nonlinearity_shape(double x)
{
    if (x >= 1.0)
        return 1.0;
    if (x <= -1.0)
        return -1.0;
    return x * (4.0 * x * x - 3.0); /* NaN stays NaN */
}

/* Step 1 of adis.h: scale error, asymmetry and nonlinearity, all of the physical rate. */
static double multiplicative(const struct adis *d, double w)
{
    const struct adis_config *c = &d->cfg;
    double v = w;

    if (c->scale_error != 0.0)
        v *= 1.0 + c->scale_error;
    if (c->asymmetry != 0.0) {
        if (w > 0.0)
            v *= 1.0 + 0.5 * c->asymmetry;
        else if (w < 0.0)
            v *= 1.0 - 0.5 * c->asymmetry;
    }
    if (c->nonlinearity != 0.0)
        v += c->nonlinearity * d->fs_dps * nonlinearity_shape(w / d->fs_dps);
    return v;
}

/* Steps 0-2 of adis.h: the rate that enters the SENS_AVG filter; updates TEMP_OUT. */
static double sensor_rate(struct adis *d, double w)
{
    const struct adis_config *c = &d->cfg;
    double temp = c->temp_c;

    if (c->temp_slope_c_per_s != 0.0) {
        temp += c->temp_slope_c_per_s * ((double)d->k * c->tau0_s);
        d->temp_counts = temp_counts(temp);
    }
    w = multiplicative(d, w);
    if (c->tempco_dps_per_c != 0.0)
        w += c->tempco_dps_per_c * (temp - FRAME_TEMP_ZERO_C);
    return w;
}

/* Steps 4-5 of adis.h: GYRO_SCALE, then GYRO_OFF. */
static double registers(const struct adis *d, double y)
{
    const struct adis_config *c = &d->cfg;

    if (c->has_gyro_scale && c->gyro_scale != ADIS_GYRO_SCALE_ONE)
        y *= (double)c->gyro_scale / (double)ADIS_GYRO_SCALE_ONE;
    if (c->gyro_off != 0)
        y += (double)c->gyro_off * ADIS_GYRO_OFF_LSB_DPS;
    return y;
}

/* The SENS_AVG cascade on one sensor-rate sample (primed by the first). */
static double filter_push(struct adis *d, double w)
{
    if (!d->primed) {
        boxcar_prime(&d->stage[0], w);
        boxcar_prime(&d->stage[1], w);
        d->primed = true;
    }
    return boxcar_push(&d->stage[1], boxcar_push(&d->stage[0], w));
}

double adis_filter_rate(struct adis *d, double rate_dps)
{
    return d ? filter_push(d, sensor_rate(d, rate_dps)) : NAN;
}

/* STATUS alarm bits of an output rate magnitude (ALM_MAG1/2 on the rate, "greater than"). */
static unsigned alarms(const struct adis_config *c, double mag_dps)
{
    return (c->alarm_dps[0] > 0.0 && mag_dps > c->alarm_dps[0] ? FRAME_ST_ALARM1 : 0u) |
           (c->alarm_dps[1] > 0.0 && mag_dps > c->alarm_dps[1] ? FRAME_ST_ALARM2 : 0u);
}

void adis_step(struct adis *d, double rate_dps, struct frame_raw *out)
{
    double w, y;
    int over, counts;
    bool ea;

    if (!d || !out)
        return;
    w = sensor_rate(d, rate_dps);
    y = registers(d, filter_push(d, w));
    counts = adis_quantize(y, d->lsb, d->cfg.sat_counts, &over);
    out->status = (uint8_t)((over ? FRAME_ST_OVER_RANGE : 0u) | d->supply_status |
                            alarms(&d->cfg, fabs((double)counts * d->lsb)));
    ea = out->status != 0;
    d->count_sum += counts;
    d->last_seq = d->seq;
    d->last_ea = ea;
    out->gyro_out = frame_gyro_word(counts, true, ea);
    out->temp_out = frame_temp_word(d->temp_counts, true, ea);
    out->range_code = (uint8_t)d->cfg.range_code;
    out->filter_m = (uint8_t)d->cfg.filter_m;
    out->seq = d->seq;
    d->seq = (uint8_t)(d->seq + 1u);
    d->k++;
}

/*
 * ANGL_OUT counts of the sum S of the GYRO_OUT counts: floor(S lsb tau0 / 0.03663). At
 * +-160 and +-320 deg/s the rate LSB is 1 and 2 angle LSB exactly, so S times that integer
 * is exact and the only rounding is the one product with tau0 (none at all when tau0 is a
 * power of two, as 1/256 s); at +-80 (0.01832, not 0.03663 / 2) the ratio is a double.
 */
static int64_t angle_counts(const struct adis *d)
{
    double units;

    switch (d->cfg.range_code) {
    case FRAME_RANGE_160:
        units = (double)d->count_sum;
        break;
    case FRAME_RANGE_320:
        units = (double)(2 * d->count_sum);
        break;
    default:
        units = (double)d->count_sum * (d->lsb / FRAME_ANGLE_LSB_DEG);
        break;
    }
    return (int64_t)floor(units * d->cfg.tau0_s);
}

static int volt_counts(double v, double lsb)
{
    return (int)nearbyint(v / lsb);
}

int adis_housekeeping(const struct adis *d, bool nd, struct frame_hk *out)
{
    double supply = d && d->cfg.has_supply ? d->cfg.supply_v : FRAME_SUPPLY_NOMINAL_V;

    if (!d || !out)
        return -EINVAL;
    out->supply_out = frame_u12_word(volt_counts(supply, FRAME_SUPPLY_LSB_V), nd, d->last_ea);
    out->aux_adc = frame_u12_word(volt_counts(d->cfg.aux_adc_v, FRAME_AUX_LSB_V), nd, d->last_ea);
    out->angl_out = frame_angle_word(angle_counts(d), nd, d->last_ea);
    out->seq = d->last_seq;
    return 0;
}
