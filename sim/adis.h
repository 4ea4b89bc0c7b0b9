/*
 * adis.h - the ADIS16250 device model between the physical rate and the output words:
 * sensor errors (scale factor, asymmetry, nonlinearity, temperature drift), averaging
 * filter, GYRO_SCALE and GYRO_OFF, rounding to 14-bit counts, saturation, flags.
 *
 * Per internal sample k (k = 0 for the first), with w the physical rate in deg/s (true
 * rate plus sensor noise, as handed to adis_step()) and FS the range (80/160/320 deg/s):
 *   0. the temperature T_k = temp_c + temp_slope_c_per_s * (k * tau0_s) (a linear ramp;
 *      constant when the slope is 0);
 *   1. multiplicative errors, all functions of the physical rate w:
 *        w1 = w (1 + scale_error) (1 + a/2) + NL FS c(w / FS)   for w > 0
 *        w1 = w (1 + scale_error) (1 - a/2) + NL FS c(w / FS)   for w < 0 (w1 = 0 at w = 0)
 *      with a = asymmetry and NL = nonlinearity (fraction of FS). The nonlinearity shape
 *      c(x) = 4x^3 - 3x (the Chebyshev polynomial T3) for |x| <= 1, c(x) = sign(x) beyond
 *      FS: odd (no zero-rate offset, no rectification of symmetric noise), |c| <= 1 with
 *      the extremes reached at x = -1, -1/2, +1/2, +1 (c = -1, +1, -1, +1), so its
 *      minimax best-fit straight line over +-FS is the ideal line itself (equiripple:
 *      nonlinearity does not change the scale factor) and the largest deviation from
 *      that line is exactly NL FS - the data sheet's "best fit straight line" spec.
 *      Exact values: 0 at 0, -NL FS at +FS/2, +NL FS at -FS/2, +NL FS at +FS, -NL FS
 *      at -FS;
 *   2. temperature drift: w2 = w1 + tempco_dps_per_c (T_k - 25 degC);
 *   3. SENS_AVG filter: two cascaded boxcars (moving averages) of L = 2^M taps at the
 *      internal rate (M = 0: none; M = 2: the triangular kernel [1 2 3 4 3 2 1]/16), on
 *      w2 in deg/s. Each stage keeps a ring of its last L inputs and their running
 *      sum in double (sum += new - old), re-summed exactly from the ring (pairwise) every
 *      L samples, so round-off cannot drift and a non-finite input is forgotten once it
 *      has left both windows (within ~3L samples). At start-up both rings are filled with
 *      the first input, as if it had been constant before: no start-up transient. The
 *      filter of a constant is that constant exactly; M = 0 passes the input unchanged;
 *   4. GYRO_SCALE: y1 = y gyro_scale / 2048 (12-bit unsigned register, 0x0800 = x1.0,
 *      LSB 1/2048, so at most 4095/2048 = x1.9995);
 *   5. GYRO_OFF: y2 = y1 + gyro_off * ADIS_GYRO_OFF_LSB_DPS (12-bit two's complement,
 *      -2048..2047, 0.018315 deg/s per LSB whatever the range). Sign convention [I]: the
 *      register is the user's bias correction and is ADDED to the output (a positive
 *      GYRO_OFF raises GYRO_OUT); the LSB is the ADIS16260 driver's scale, inferred, not
 *      confirmed for the ADIS16250;
 *   6. counts = round-to-nearest(y2 / lsb) (nearbyint: ties to even under the default
 *      rounding mode), on a value first clamped to +-(sat + 1) so that no conversion
 *      overflows (NaN counts as saturated high);
 *   7. |counts| > sat -> counts = +-sat, STATUS over-range (0x10) set; EA is set in
 *      GYRO_OUT and TEMP_OUT iff any STATUS bit is set (here: over-range; not sticky, it
 *      describes this sample only);
 *   8. GYRO_OUT = counts | ND (always: every internal sample is new data for a host that
 *      reads at the internal rate) | EA; TEMP_OUT from T_k:
 *      round-to-nearest((T_k - 25) / 0.1453) clamped to -2048..2047, ND set, EA as
 *      GYRO_OUT;
 *   9. the sequence counter counts internal samples: the first frame has 0, wrapping
 *      255 -> 0;
 *  10. housekeeping registers (adis_housekeeping()): SUPPLY_OUT = round(supply_v /
 *      1.8315 mV) and AUX_ADC = round(aux_adc_v / 0.6105 mV), constant; a supply below
 *      4.75 V or above 5.25 V sets STATUS bit 0 or 1 (and so EA) in every sample;
 *      ANGL_OUT integrates the rate the device outputs: with S the sum of the GYRO_OUT
 *      counts of the samples output so far (an exact int64), ANGL_OUT = floor(S lsb
 *      tau0_s / 0.03663 deg) modulo 2^14, scaled once from S (no rounding accumulates;
 *      see adis.c for the exact cases). Saturated samples enter with their clipped counts,
 *      as the device's own integrator would see them. tau0_s must be > 0 for an angle.
 * Every optional setting at its neutral value (0, has_gyro_scale false or gyro_scale
 * 0x0800) skips or is exact in its step: the output is bit-identical to a device without it.
 * Rate quantization adds white rate noise of variance lsb^2/12 per sample (effective
 * N_q^2 = lsb^2 tau0 / 12) when the signal is dithered by >= ~0.5 LSB of noise.
 */
#ifndef GB_ADIS_H
#define GB_ADIS_H

#include <stdbool.h>
#include <stdint.h>

#include "core/adis_limits.h" /* the register limits: ADIS_GYRO_OFF_MIN, ADIS_SAT_MAX, ... */
#include "core/frame.h"

/**
 * Device settings. Fields after temp_c are optional: zero (has_gyro_scale false) is no
 * effect, so a designated initializer that leaves them out keeps the plain device.
 */
struct adis_config {
    unsigned range_code;       /* FRAME_RANGE_80/160/320 */
    int sat_counts;            /* 1..8191, default 4368 */
    unsigned filter_m;         /* 0..7 */
    double temp_c;             /* temperature at the first sample, degC */
    double temp_slope_c_per_s; /* linear temperature ramp, degC/s; 0 = constant */
    double tau0_s;             /* internal sample period, s (> 0 when the slope is not 0) */
    double tempco_dps_per_c;   /* bias temperature coefficient: + tempco (T - 25 degC) */
    double scale_error;        /* fraction: w (1 + e); |e| < 0.5 */
    double asymmetry;          /* fraction: (1 + a/2) for w > 0, (1 - a/2) for w < 0 */
    double nonlinearity;       /* fraction of FS, 0..0.1: largest deviation NL FS */
    bool has_gyro_scale;       /* false: GYRO_SCALE at its default 0x0800 */
    unsigned gyro_scale;       /* GYRO_SCALE register, 0..0x0FFF (when has_gyro_scale) */
    int gyro_off;              /* GYRO_OFF register, -2048..2047 LSB (0.018315 deg/s) */
    bool has_supply;           /* false: the nominal 5.0 V (no supply STATUS bit) */
    double supply_v;           /* supply voltage, 0..ADIS_SUPPLY_MAX_V (when has_supply) */
    double aux_adc_v;          /* AUX_ADC input, 0..ADIS_AUX_MAX_V */
    double alarm_dps[2];       /* magnitude alarms 1 and 2 (ALM_MAG1/2, source the rate):
                                  STATUS alarm bit and EA while |counts x LSB| > it; 0 = off */
};

struct adis;

/**
 * adis_create() - a device.
 * Return: it, or NULL with errno EINVAL (bad config: @cfg NULL, range code not 1/2/4,
 * sat_counts not 1..8191, filter_m > 7, temp_c not finite; a non-finite optional value;
 * temp_slope_c_per_s not 0 without a finite tau0_s > 0, tau0_s < 0; |scale_error| or
 * |asymmetry| >= 0.5, nonlinearity not 0..0.1, |tempco_dps_per_c| >= 1, gyro_scale >
 * 0x0FFF, gyro_off not -2048..2047, supply_v or aux_adc_v outside its 12-bit register)
 * or ENOMEM.
 */
struct adis *adis_create(const struct adis_config *cfg);

/** adis_destroy() - free; NULL does nothing. */
void adis_destroy(struct adis *d);

/** adis_lsb() - the GYRO_OUT LSB in deg/s of this device's range (frame_range_lsb); 0 for NULL. */
double adis_lsb(const struct adis *d);

/**
 * adis_step() - one internal sample: the physical rate in (deg/s: true rate plus sensor
 * error), the frame fields out (caller-owned; all six fields written). NULL does nothing.
 */
void adis_step(struct adis *d, double rate_dps, struct frame_raw *out);

/**
 * adis_housekeeping() - the housekeeping registers after the last adis_step() (step 10):
 * SUPPLY_OUT, AUX_ADC, ANGL_OUT with ND = @nd and EA of that sample, and its sequence
 * counter. Return: 0, or -EINVAL for a NULL pointer.
 */
int adis_housekeeping(const struct adis *d, bool nd, struct frame_hk *out);

/**
 * adis_filter_rate() - steps 0-1 of adis_step() (the error model and the SENS_AVG filter)
 * without the registers, rounding or flags: the filtered rate in deg/s, for simulating a
 * record that was filtered but is known only as rates. Shares the filter state with
 * adis_step() (use one or the other on a device). NaN for NULL.
 */
double adis_filter_rate(struct adis *d, double rate_dps);

/**
 * adis_quantize() - steps 2-3 alone (no filter, no state): counts for a rate; sets
 * *over_range (if not NULL) to 1 when saturated, else 0. For the analyzer's
 * re-simulation. @lsb > 0 expected (0 or a quotient that overflows saturates);
 * @sat_counts is clamped to 0..8191, so no input can overflow the conversion.
 */
int adis_quantize(double rate_dps, double lsb, int sat_counts, int *over_range);

#endif
