/*
 * profile.h - the true angular rate a simulated gyro is turned at (deg/s), as a function
 * of time: a scene's `profile = TEXT`. The simulator adds the profile's rate to the sensor
 * error (noise.h) of each sample, before the device model (adis.h).
 *
 * Grammar of TEXT (blanks are spaces or tabs; keywords are lower case; RATE, TIME, FREQ
 * and ANGLE are a number and a unit read by unit_parse() of units.h as UNIT_RATE,
 * UNIT_TIME, UNIT_FREQ and UNIT_ANGLE, e.g. "10 deg/s", "2 min", "0.5 Hz", "90 deg"; the
 * unit is one word without blanks and may follow the number directly, "10deg/s"):
 *
 *   profile  := "" | "zero"
 *             | "constant" RATE
 *             | "sine" RATE FREQ [ "phase" ANGLE ]
 *             | "steps" RATE TIME { "," RATE TIME }
 *             | "file" PATH
 *
 *   zero      0 deg/s (also the empty or all-blank text, and a NULL text).
 *   constant  the rate, at every t.
 *   sine      A sin(2 pi f t + phi): A the amplitude (any finite rate; a negative one
 *             flips the sign), f > 0 the frequency, phi the phase (default 0). Evaluated
 *             as A sin(2 pi frac(f t) + phi) with frac(x) = x - floor(x) (exact), so the
 *             argument stays below 2 pi + phi however long the run; when f t is exact
 *             (e.g. 0.5 Hz) the quarter periods give sin() exactly pi/2, pi, 3 pi/2.
 *   steps     a list of (rate r_i, duration d_i > 0) held in turn from t = 0: step i
 *             starts at s_i = d_0 + ... + d_{i-1} (s_0 = 0; the running double sum) and
 *             holds on [s_i, s_{i+1}) -- at exactly t = s_i the new step has started.
 *             The list does not repeat: after its end the last rate holds for ever (so
 *             the last duration only marks the end of the list). Before t = 0 the first
 *             rate holds.
 *   file      a piecewise-linear profile from a CSV file (a turntable schedule or a
 *             trajectory's rate). PATH is the rest of the text, blanks trimmed at both
 *             ends, optionally in double quotes; a relative PATH is taken relative to
 *             @base_dir (the scene file's directory), an absolute one as it is.
 *
 * The CSV file: one point `time_s,rate_dps` per line (time in seconds, rate in deg/s,
 * blanks around the fields allowed, CR LF accepted). Blank lines and lines starting with
 * '#' are skipped, and '#' starts a comment on a data line too; one header line (any
 * line whose first field is not a number) is allowed before the first point. Times must
 * be finite and strictly increasing, rates finite; at least one point. A line is at most
 * PROFILE_LINE_MAX bytes (longer: an error at that line); the file must be a regular file
 * (a FIFO or a device such as /dev/zero is refused: core/infile.h). Between points the
 * rate is interpolated linearly, exactly the point's rate at a point's time; before the
 * first point the first rate holds, after the last point the last rate holds. Errors
 * name the file and line: "dir/tt.csv:7: time 1.5 s is not after the previous point's 2 s".
 *
 * Sampling: the simulator samples the true rate at t_k = k tau0 (k = 0, 1, ...; the
 * same t_k as the noise terms'), a point sample, no averaging over the sample period:
 * the device model's SENS_AVG filter averages afterwards, on the sum of true rate and
 * error, as the real device does. profile_sample() is that rule.
 */
#ifndef GB_PROFILE_H
#define GB_PROFILE_H

#include <stddef.h>
#include <stdint.h>

#define PROFILE_LINE_MAX 4096 /* bytes of a profile CSV line, its '\n' excluded */
#define PROFILE_ERR_MAX  256  /* a comfortable size for profile_parse()'s @err */

struct profile;

/**
 * profile_parse() - parse @text (grammar above) into a new profile.
 * @text:     the profile text; NULL or blank is the zero profile
 * @base_dir: the directory a relative file PATH is taken from; NULL or "" for the
 *            current directory
 * @out:      receives the profile (free with profile_destroy()); untouched on error
 * @err:      (may be NULL) receives a message on error, quoting the offending part of
 *            @text, e.g. "sine: frequency '0 Hz' must be > 0" or "unknown profile kind
 *            'ramp' (want zero, constant, sine, steps or file)"; for a file error it
 *            names the file and line. It does not repeat the whole @text: the scene
 *            parser prefixes its own "scene.ini:LINE: profile = '...': ". "" on success.
 * Return: 0; -EINVAL a syntax or value error (also a NULL @out), or a bad CSV file;
 * the negative errno of opening or reading the file (-ENOENT, -EACCES, -EISDIR, -EIO
 * ...); -ENOMEM.
 */
int profile_parse(const char *text, const char *base_dir, struct profile **out, char *err,
                  size_t errsz);

/**
 * profile_rate() - the true rate at time @t_s (seconds from the start of the run), deg/s.
 * Pure: no state, any order of calls, any t (NaN gives NaN except for zero and constant).
 * Exact for zero, constant and steps (the written rate itself), and for file at the
 * points' times. A NULL @p is the zero profile.
 */
double profile_rate(const struct profile *p, double t_s);

/**
 * profile_sample() - the true rate of sample @k at period @tau0_s: profile_rate() at
 * t_k = (double)k * tau0_s (exact for k < 2^53 up to the one rounding of the product).
 */
double profile_sample(const struct profile *p, uint64_t k, double tau0_s);

/** profile_kind() - "zero", "constant", "sine", "steps" or "file"; "zero" for NULL. */
const char *profile_kind(const struct profile *p);

/**
 * profile_describe() - a canonical one-line description into @buf (e.g. "sine 5 deg/s
 * 0.5 Hz phase 90 deg", "steps 0 deg/s 10 s, 30 deg/s 20 s", "file dir/tt.csv (120
 * points, 0 s to 60 s)") for headers and logs. Numbers are written with 15 digits, or 17
 * when 15 do not read back exactly, so parsing the text of a non-file profile again gives
 * the same profile. Return: as snprintf.
 */
int profile_describe(const struct profile *p, char *buf, size_t size);

/** profile_destroy() - free; NULL does nothing. */
void profile_destroy(struct profile *p);

#endif
