/*
 * adis_limits.h - the ADIS16250's register and word limits: the one home of the device
 * constants that both the scene reader (core/scene.h checks a scene against them) and the
 * device model (sim/adis.h enforces them) need. The wire layout and the LSB scales of the
 * output words stay in core/frame.h; this header only bounds what the registers hold.
 *
 * Sources: Analog Devices ADIS16250 data sheet (GYRO_OUT, TEMP_OUT, SUPPLY_OUT, AUX_ADC,
 * SENS_AVG, SMPL_PRD, GYRO_SCALE, GYRO_OFF); [I] marks an inferred value.
 */
#ifndef GB_ADIS_LIMITS_H
#define GB_ADIS_LIMITS_H

#include "core/frame.h"

/* GYRO_OUT: 14-bit two's complement counts. */
#define ADIS_GYRO_COUNTS_MIN (-8192)
#define ADIS_GYRO_COUNTS_MAX 8191
#define ADIS_SAT_MAX         8191 /* largest 14-bit two's-complement magnitude that fits +/- */
#define ADIS_SAT_DEFAULT     4368 /* saturation limit of a scene's gyro by default, LSB */

/* TEMP_OUT: 12-bit two's complement counts around FRAME_TEMP_ZERO_C. */
#define ADIS_TEMP_OUT_MIN (-2048)
#define ADIS_TEMP_OUT_MAX 2047

/* SUPPLY_OUT and AUX_ADC: 12-bit unsigned counts. */
#define ADIS_U12_MAX 4095

/* SENS_AVG[2:0]: filter M, 2^M taps. */
#define ADIS_FILTER_M_MAX 7u

/* SMPL_PRD: bit 7 selects the time base t_B, bits 6:0 are N_S; tau0 = t_B (N_S + 1). */
#define ADIS_SMPL_PRD_MAX     0xFFu
#define ADIS_SMPL_PRD_TB_BIT  0x80u
#define ADIS_SMPL_PRD_NS_MASK 0x7Fu
#define ADIS_SMPL_TB_FAST_S   1.953e-3 /* time base, bit 7 = 0 */
#define ADIS_SMPL_TB_SLOW_S   60.54e-3 /* time base, bit 7 = 1 */

/* GYRO_OFF and GYRO_SCALE registers. */
#define ADIS_GYRO_OFF_LSB_DPS 0.018315 /* deg/s per GYRO_OFF LSB [I] (ADIS16260 driver) */
#define ADIS_GYRO_OFF_MIN     (-2048)  /* 12-bit two's complement */
#define ADIS_GYRO_OFF_MAX     2047
#define ADIS_GYRO_SCALE_ONE   0x0800u /* x1.0; LSB 1/2048 */
#define ADIS_GYRO_SCALE_MAX   0x0FFFu /* 12-bit unsigned */

/* Limits of the error model, checked by adis_create() and by the scene reader. */
#define ADIS_SCALE_ERROR_MAX  0.5                                 /* |scale_error| < 50 % */
#define ADIS_ASYMMETRY_MAX    0.5                                 /* |asymmetry| < 50 % */
#define ADIS_NONLINEARITY_MAX 0.1                                 /* nonlinearity 0..10 % of FS */
#define ADIS_TEMPCO_MAX       1.0                                 /* |tempco| < 1 deg/s/degC */
#define ADIS_SUPPLY_MAX_V     (ADIS_U12_MAX * FRAME_SUPPLY_LSB_V) /* 12-bit SUPPLY_OUT */
#define ADIS_AUX_MAX_V        (ADIS_U12_MAX * FRAME_AUX_LSB_V)    /* 12-bit AUX_ADC */

/* The temperatures TEMP_OUT can hold, degC. */
#define ADIS_TEMP_OUT_LO_C (FRAME_TEMP_ZERO_C + ADIS_TEMP_OUT_MIN * FRAME_TEMP_LSB_C)
#define ADIS_TEMP_OUT_HI_C (FRAME_TEMP_ZERO_C + ADIS_TEMP_OUT_MAX * FRAME_TEMP_LSB_C)

#endif
