/*
 * simrun.h - one simulated run of a scene: per gyro a noise generator (noise.h) and a
 * device (adis.h), stepped sample by sample into encoded raw-mirror frames.
 *
 * Host reads (bench/readout.h): simrun_step() is one read at the scene's read_rate. It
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

#include "frame.h"
#include "scene.h"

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
 * (its CAN id is sc->gyro[i].can_id). @raw (may be NULL) gets the decoded fields.
 * Return: 0, or -ENODATA once sc->reads reads have been made (the internal samples after
 * the last read, if any, are not simulated).
 */
int simrun_step(struct simrun *r, uint8_t out[][FRAME_DLC], struct frame_raw *raw);

/**
 * simrun_truth() - gyro @i's truth for the internal sample the last simrun_step() read
 * (requires a run created with truth; else the parts are 0). Return: 0 or -EINVAL.
 */
int simrun_truth(const struct simrun *r, size_t i, struct simrun_truth *t);

/** simrun_index() - internal samples stepped so far (per gyro). */
uint64_t simrun_index(const struct simrun *r);

/** simrun_reads() - host reads made so far (frames per gyro). */
uint64_t simrun_reads(const struct simrun *r);

/**
 * simrun_end_frame() - the end-of-run payload (id sc->end_id): its count is the number of
 * reads made (frames sent per gyro), which equals the internal samples when read_rate =
 * rate.
 */
void simrun_end_frame(const struct simrun *r, uint8_t out[FRAME_DLC]);

#endif
