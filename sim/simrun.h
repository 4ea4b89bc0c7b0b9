/*
 * simrun.h - one simulated run of a scene: per gyro a noise generator (noise.h) and a
 * device (adis.h), stepped sample by sample into encoded raw-mirror frames (or, for
 * format = j1939 gyros, J1939 ARI messages: simrun_step_frames()).
 *
 * Host reads (core/readout.h): simrun_step() is one read at the scene's read_rate. It
 * steps the internal samples up to K(j) = floor(j rate / read_rate) and returns the
 * newest: ND set iff that sample is new since the previous read, seq = the internal
 * sample's counter. With read_rate = rate (the default) a read is a sample, as before.
 *
 * Pure: no clock, no socket, no file. gyro-sim adds pacing and the output; tests step it
 * directly. The same scene and seed always give the same frames, byte for byte.
 */
#ifndef GB_SIMRUN_H
#define GB_SIMRUN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "core/frame.h"
#include "core/scene.h"

#define SIMRUN_BLOCK 1024 /* noise samples generated per gyro per refill */

struct simrun;

/** What one gyro's sample was made of (for --truth files), deg/s. */
struct simrun_truth {
    double true_dps;         /* the profile's true rate at t_k = k tau0 */
    double bias_dps;         /* the constant bias */
    double part[TERM_COUNT]; /* each noise term's contribution (0 when absent) */
    double input_dps;        /* their sum: the device's physical input */
    int16_t counts;          /* GYRO_OUT data as sent */
};

/**
 * simrun_create() - a run of @sc with @seed. The scene must stay valid while the run lives.
 * Each gyro's profile text is parsed here (relative files from sc->base_dir).
 * @truth: keep each term's contribution for simrun_step()'s truth output (costs
 * SIMRUN_BLOCK x TERM_COUNT (7) doubles per gyro).
 * Return: the run, or NULL with errno EINVAL (@err, when not NULL, says why: a bad
 * profile names the scene file and line) or ENOMEM.
 */
struct simrun *simrun_create(const struct scene *sc, uint64_t seed, bool truth, char *err,
                             size_t errsz);

/** simrun_destroy() - free; NULL does nothing. */
void simrun_destroy(struct simrun *r);

/**
 * simrun_step() - the next host read of every gyro: @out[i] gets gyro i's 8 payload bytes
 * (its CAN id is scene_gyro_id(&sc->gyro[i])). @raw (may be NULL) gets the decoded fields.
 * Return: 0, or -ENODATA once sc->reads reads have been made (the internal samples after
 * the last read, if any, are not simulated).
 */
int simrun_step(struct simrun *r, uint8_t out[][FRAME_DLC], struct frame_raw *raw);

/**
 * simrun_truth() - gyro @i's truth for the internal sample the last simrun_step() read
 * (requires a run created with truth; else the parts are 0). Return: 0 or -EINVAL.
 */
int simrun_truth(const struct simrun *r, size_t i, struct simrun_truth *t);

/**
 * simrun_saturated() - gyro @i's internal samples so far whose STATUS has the over-range
 * bit (the device clipped them: the analyzer drops them as missing); 0 for a bad @i.
 */
uint64_t simrun_saturated(const struct simrun *r, size_t i);

/** What the scene's deterministic rate does against a gyro's range (simrun_forecast()). */
struct simrun_forecast {
    double first_s;   /* the first sample time beyond the range, s */
    double rate_dps;  /* the rate there (bias + R t + profile), deg/s */
    double share;     /* the share of the run's samples beyond it, 0..1 (of those looked at) */
    double range_dps; /* the range: sat_counts x LSB */
};

/**
 * simrun_forecast() - before the run: whether gyro @i's deterministic rate, the constant
 * bias + R t (the rate ramp) + the profile's rate, goes beyond its range (sat_counts x
 * LSB) within the scene's duration; the noise terms are left out (they saturate by chance,
 * counted after the run by simrun_saturated()). Every internal sample is looked at up to
 * SIMRUN_FORECAST_MAX of them, then that many evenly spaced (a profile faster than that
 * spacing may be missed). Return: 1 with @fc filled when it does, 0 when not or a bad @i.
 */
int simrun_forecast(const struct simrun *r, size_t i, struct simrun_forecast *fc);

#define SIMRUN_FORECAST_MAX (1u << 22)

/** simrun_index() - internal samples stepped so far (per gyro). */
uint64_t simrun_index(const struct simrun *r);

#define SIMRUN_FRAME_MAX  64                    /* payload bytes of the longest frame a run sends */
#define SIMRUN_FRAMES_MAX (2 * SCENE_MAX_GYROS) /* frames of one read, at most */

/** One frame to send. */
struct simrun_frame {
    uint32_t id;   /* 11-bit, or 29-bit when extended */
    bool extended; /* 29-bit id (J1939, id_format = extended) */
    bool fd;       /* a CAN FD frame (format = fd-batch), sent with BRS */
    uint8_t len;   /* payload bytes */
    uint8_t data[SIMRUN_FRAME_MAX];
};

/**
 * simrun_step_frames() - simrun_step() (@raw, SCENE_MAX_GYROS long or NULL, gets the
 * device fields), then the read's frames in @fr (SIMRUN_FRAMES_MAX long; *@n of them): one
 * raw-mirror frame per format = raw gyro (gyro order), each followed by its housekeeping frame
 * (frame.h) when the read is one of its housekeeping reads (scene.h: reads 0, P, 2P, ...;
 * ND as the raw frame's), then, for each format = fd-batch gyro whose batch is full (batch
 * reads, or the run's last read), its CAN FD batch frame (frame.h), then one J1939 ARI per
 * source address
 * (scene_ari_messages() order). ARI content per axis: the rate GYRO_OUT counts x LSB in deg/s,
 * re-quantized by the encoder to 1/128 deg/s; FOM 2 when the sample is over range (STATUS bit 4;
 * the encoder also sends 2 beyond +-250 deg/s), 1 when EA is set for another reason (any other
 * STATUS bit), else 0; axes of no gyro: not available (0xFFFF, FOM 3). Latency (SPN 4989), the
 * model's, not a measurement: the SENS_AVG group delay of the device model, two cascaded boxcars of
 * 2^M taps, (2^M - 1) tau0, plus one internal sample period tau0 for the register update the host
 * reads (2^M tau0 in all: 10 ms at 100 Hz, M = 0), the largest of the message's gyros, clamped to
 * 125 ms by the encoder. Return: 0, or -ENODATA once sc->samples samples have been produced.
 */
int simrun_step_frames(struct simrun *r, struct simrun_frame *fr, size_t *n, struct frame_raw *raw);

/** simrun_ari_latency_ms() - the latency sent for a gyro of filter M at @tau0_s, ms. */
double simrun_ari_latency_ms(unsigned filter_m, double tau0_s);

/** simrun_reads() - host reads made so far (frames per gyro). */
uint64_t simrun_reads(const struct simrun *r);

/**
 * simrun_end_frame() - the end-of-run payload (id sc->end_id): its count is the number of
 * reads made (frames sent per gyro), which equals the internal samples when read_rate =
 * rate; its stopped flag is set when fewer reads were made than the scene holds (a run
 * stopped by a signal).
 */
void simrun_end_frame(const struct simrun *r, uint8_t out[FRAME_DLC]);

#endif
