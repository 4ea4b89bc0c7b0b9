/*
 * busload.c - CAN frame lengths and the worst-case bus budget of a scene (see busload.h).
 */
#include "core/busload.h"

#include "core/adis_limits.h"
#include "core/frame.h"
#include "core/scene.h"
#include "core/units.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CC_HEADER_SFF    19u /* SOF, id 11, RTR, IDE, r0, DLC 4 */
#define CC_HEADER_EFF    39u /* SOF, id 11, SRR, IDE, id 18, RTR, r1, r0, DLC 4 */
#define CC_CRC_FIELD     16u /* CRC 15 + delimiter */
#define FOOTER_BITS      9u  /* ACK slot, ACK delimiter, EOF 7 */
#define INTERMISSION     3u
#define FD_ARB_SFF       17u /* SOF, id 11, RRS, IDE, FDF, res, BRS */
#define FD_ARB_EFF       36u /* SOF, id 11, SRR, IDE, id 18, RRS, FDF, res, BRS */
#define FD_CTRL_DATA     5u  /* ESI, DLC 4: the data phase's part of the header */
#define FD_STUFF_COUNT   4u  /* stuff count: 3 bits Gray code + parity */
#define FD_CRC_DELIMITER 1u
#define FD_MAX_BYTES     64u

/* Worst-case stuff bits over @bits bits: one after the first 5 equal, then every 4. */
static unsigned stuff_bits(unsigned bits)
{
    return bits > 0 ? (bits - 1u) / 4u : 0u;
}

unsigned busload_frame_bits(unsigned data_bytes, bool extended, bool worst_case)
{
    unsigned stuffed;

    if (data_bytes > 8u)
        return 0;
    stuffed = (extended ? CC_HEADER_EFF : CC_HEADER_SFF) + 8u * data_bytes + CC_CRC_FIELD;
    if (worst_case)
        stuffed += stuff_bits(stuffed);
    return stuffed + FOOTER_BITS + INTERMISSION;
}

/* The valid CAN FD payload length at or above @n (n <= 64). */
static unsigned fd_len(unsigned n)
{
    static const unsigned lens[] = {8, 12, 16, 20, 24, 32, 48, 64};

    for (size_t i = 0; i < sizeof lens / sizeof lens[0]; i++)
        if (n <= lens[i])
            return n <= 8u ? n : lens[i];
    return FD_MAX_BYTES;
}

int busload_fd_frame_bits(unsigned data_bytes, bool extended, bool worst_case,
                          unsigned *nominal_bits, unsigned *data_bits)
{
    unsigned n, arb, dyn, crc, crc_field, arb_stuff = 0, dyn_stuff = 0;

    if (data_bytes > FD_MAX_BYTES)
        return -EINVAL;
    n = fd_len(data_bytes);
    arb = extended ? FD_ARB_EFF : FD_ARB_SFF;
    dyn = arb + FD_CTRL_DATA + 8u * n; /* SOF .. last data bit: dynamic stuffing */
    if (worst_case) {
        arb_stuff = stuff_bits(arb);
        dyn_stuff = stuff_bits(dyn);
    }
    crc = n <= 16u ? 17u : 21u;
    crc_field = FD_STUFF_COUNT + crc;
    crc_field += (crc_field + 3u) / 4u; /* fixed stuff bits, always there */
    if (nominal_bits)
        *nominal_bits = arb + arb_stuff + FD_CRC_DELIMITER + FOOTER_BITS + INTERMISSION;
    if (data_bits)
        *data_bits = (dyn - arb) + (dyn_stuff - arb_stuff) + crc_field;
    return 0;
}

static bool good_rate(double bps)
{
    return isfinite(bps) && bps > 0.0;
}

double busload_fd_frame_s(unsigned data_bytes, bool extended, bool worst_case, double nominal_bps,
                          double data_bps)
{
    unsigned nom, dat;

    if (!good_rate(nominal_bps) || !good_rate(data_bps) ||
        busload_fd_frame_bits(data_bytes, extended, worst_case, &nom, &dat))
        return NAN;
    return (double)nom / nominal_bps + (double)dat / data_bps;
}

/* The one rule: worst-case load fraction of @n frames of @bits at @rate on @bitrate. */
/* @bits: the worst-case bits of one sample period's frames. */
static double load_of(double bits, double rate, double bitrate)
{
    return rate * bits / bitrate;
}

/* The scene's CAN FD data-phase bit rate (a scene made by hand may leave it 0). */
static double fd_data_bps(const struct scene *sc)
{
    return sc->fd_data_bitrate_bps > 0.0 ? sc->fd_data_bitrate_bps : 2e6;
}

/*
 * The frames of one read period: raw-mirror frames (11- or 29-bit id), J1939 ARI
 * (29-bit), and each housekeeping frame's share 1 / P (one every P reads, scene.h).
 */
static void period_frames(const struct scene *sc, struct busload_result *r)
{
    struct scene_ari ari[SCENE_MAX_GYROS];
    size_t nari = scene_ari_messages(sc, ari);
    double bits = (double)nari * (double)busload_frame_bits(BUSLOAD_FRAME_BYTES, true, true);

    r->frames_per_period = nari;
    r->hk_frames_per_period = 0.0;
    r->fd_frames_per_period = 0.0;
    for (size_t i = 0; i < sc->ngyros; i++) {
        const struct scene_gyro *g = &sc->gyro[i];
        double fb = (double)busload_frame_bits(BUSLOAD_FRAME_BYTES, g->extended, true);
        if (g->format == SCENE_FMT_FD_BATCH) {
            double share = 1.0 / (double)g->batch;
            unsigned nom = 0, dat = 0;
            (void)busload_fd_frame_bits(frame_batch_len(g->batch), g->extended, true, &nom, &dat);
            r->fd_frames_per_period += share;
            bits += share * ((double)nom + (double)dat * sc->bitrate_bps / fd_data_bps(sc));
            continue;
        }
        if (g->format != SCENE_FMT_RAW)
            continue;
        r->frames_per_period++;
        bits += fb;
        if (g->has_housekeeping) {
            double share = 1.0 / (double)scene_housekeeping_period(sc, g);
            r->hk_frames_per_period += share;
            bits += fb * share;
        }
    }
    r->period_bits = bits;
}

/* The SMPL_PRD value with the highest rate whose load fits; -1 if none. */
static int fastest_smpl_prd(const struct busload_result *r, double *hz)
{
    int best = -1;

    *hz = 0.0;
    for (unsigned v = 0; v <= ADIS_SMPL_PRD_MAX; v++) {
        double tb = (v & ADIS_SMPL_PRD_TB_BIT) ? ADIS_SMPL_TB_SLOW_S : ADIS_SMPL_TB_FAST_S;
        double rate = 1.0 / (tb * (double)((v & ADIS_SMPL_PRD_NS_MASK) + 1u));
        if (load_of(r->period_bits, rate, r->bitrate_bps) <= BUSLOAD_LIMIT && rate > *hz) {
            best = (int)v;
            *hz = rate;
        }
    }
    return best;
}

int busload_scene(const struct scene *sc, double bitrate, struct busload_result *res)
{
    static const double std_rates[] = BUSLOAD_STD_BITRATES;
    struct busload_result r;
    double max_rate;

    /* frames go out once per host read: the read rate (the internal rate when unset) */
    double frame_hz = sc && sc->read_rate_hz > 0.0 ? sc->read_rate_hz : sc ? sc->rate_hz : 0.0;

    if (!sc || !res || !good_rate(bitrate) || sc->ngyros == 0 || !good_rate(frame_hz))
        return -EINVAL;
    memset(&r, 0, sizeof r);
    r.bitrate_bps = bitrate;
    r.ngyros = sc->ngyros;
    r.rate_hz = frame_hz;
    r.frame_bits = busload_frame_bits(BUSLOAD_FRAME_BYTES, false, true);
    period_frames(sc, &r);
    r.frames_per_s =
        ((double)r.frames_per_period + r.hk_frames_per_period + r.fd_frames_per_period) * r.rate_hz;
    r.bits_per_s = r.period_bits * r.rate_hz;
    r.load = load_of(r.period_bits, r.rate_hz, bitrate);
    r.fits = r.load <= BUSLOAD_LIMIT;
    /* the highest rate that fits, nudged down until the rule itself agrees */
    max_rate = BUSLOAD_LIMIT * bitrate / r.period_bits;
    while (max_rate > 0.0 && load_of(r.period_bits, max_rate, bitrate) > BUSLOAD_LIMIT)
        max_rate = nextafter(max_rate, 0.0);
    r.max_rate_hz = max_rate;
    r.max_smpl_prd = fastest_smpl_prd(&r, &r.max_smpl_prd_hz);
    for (size_t i = 0; i < sizeof std_rates / sizeof std_rates[0]; i++)
        if (load_of(r.period_bits, r.rate_hz, std_rates[i]) <= BUSLOAD_LIMIT) {
            r.min_bitrate_bps = std_rates[i];
            break;
        }
    *res = r;
    return 0;
}

/*
 * A percentage of @frac with 3 significant digits, or more when 3 would make a load on
 * the other side of the limit print as the limit itself (80.04 % shown as "80").
 */
static void format_pct(char *buf, size_t size, double frac)
{
    for (int prec = 3; prec <= 17; prec++) {
        snprintf(buf, size, "%.*g", prec, 100.0 * frac);
        if ((strtod(buf, NULL) / 100.0 > BUSLOAD_LIMIT) == (frac > BUSLOAD_LIMIT))
            return;
    }
}

int busload_format(const struct busload_result *res, char *buf, size_t size)
{
    char pct[32];

    if (!res)
        return -EINVAL;
    format_pct(pct, sizeof pct, res->load);
    return snprintf(buf, size, "bus load %s %% of %g kbit/s worst case (%.6g frames/s)", pct,
                    res->bitrate_bps / 1e3, res->frames_per_s);
}

bool busload_fits(const struct busload_result *res, char *msg, size_t msgsz)
{
    char lim[32], buf[BUSLOAD_MSG_MAX];
    int n;

    if (!res) {
        if (msg && msgsz)
            snprintf(msg, msgsz, "no bus budget");
        return false;
    }
    n = busload_format(res, buf, sizeof buf);
    if (!res->fits && n > 0 && (size_t)n < sizeof buf) {
        char *p = buf + n;
        size_t left = sizeof buf - (size_t)n;
        snprintf(lim, sizeof lim, "%g", 100.0 * BUSLOAD_LIMIT);
        n = snprintf(p, left, " exceeds the %s %% limit; would fit: rate <= %.4g Hz for %zu %s",
                     lim, res->max_rate_hz, res->ngyros, res->ngyros == 1 ? "gyro" : "gyros");
        if (n > 0 && (size_t)n < left) {
            p += n;
            left -= (size_t)n;
            if (res->max_smpl_prd >= 0)
                n = snprintf(p, left, " (smpl_prd = 0x%02X, %.4g Hz)", (unsigned)res->max_smpl_prd,
                             res->max_smpl_prd_hz);
            else
                n = snprintf(p, left, " (no smpl_prd is that slow)");
        }
        if (n > 0 && (size_t)n < left) {
            p += n;
            left -= (size_t)n;
            if (res->min_bitrate_bps > 0.0)
                snprintf(p, left, ", or bitrate %g kbit/s", res->min_bitrate_bps / 1e3);
            else
                snprintf(p, left, "; no classical CAN bitrate up to %g kbit/s carries this rate",
                         BUSLOAD_MAX_BITRATE / 1e3);
        }
    }
    if (msg && msgsz) {
        size_t len = strnlen(buf, msgsz - 1);
        memcpy(msg, buf, len);
        msg[len] = '\0';
    }
    return res->fits && res->load <= BUSLOAD_LIMIT;
}

int busload_parse_bitrate(const char *text, double *bps)
{
    const char *why = "";
    char *end;
    double v;

    if (!text || !bps)
        return -EINVAL;
    errno = 0;
    v = strtod(text, &end);
    if (end != text && errno == 0 && (*end == 'k' || *end == 'M') && end[1] == '\0')
        v *= *end == 'k' ? 1e3 : 1e6;
    else if (end == text || errno || *end)
        if (unit_parse(text, UNIT_BITRATE, &v, &why) != 0)
            return -EINVAL;
    if (!(v >= BUSLOAD_MIN_BITRATE && v <= BUSLOAD_MAX_BITRATE))
        return -EINVAL;
    *bps = v;
    return 0;
}
