/*
 * plot.h - the report's figures through gnuplot (PNG and SVG), for people to look at.
 *
 * Per analyzed gyro NAME, into a directory:
 *   NAME-adev.png/.svg  Allan deviation (rate convention, deg/s) against tau (s), log-log:
 *                       the estimates with their 68.3 % interval band, the fitted total
 *                       and each fitted term (IEEE Std 952 basis), and the total of the
 *                       effective truth when the scene injected the terms
 *   NAME-ma.png/.svg    the moving average of the rate (deg/s) against time (s), the
 *                       stationarity analysis's curve (counts records only)
 *   NAME-adev.dat, NAME-model.dat, NAME-ma.dat, NAME.gp
 *                       the numbers and the gnuplot script: `gnuplot NAME.gp` in that
 *                       directory draws them again
 * The data files are written here; gnuplot (the program, found on PATH) only draws.
 * The model curves use the unfiltered basis: with a SENS_AVG filter the estimates fall
 * below them at tau shorter than a few filter lengths, as the filter makes them.
 */
#ifndef GB_PLOT_H
#define GB_PLOT_H

#include "analysis/report.h"

/**
 * plot_write() - the figures of every analyzed gyro of @r into @dir (created if
 * missing, mode 0755), drawn by @gnuplot (a program name or path; NULL: "gnuplot").
 * @tau0: per gyro as in r->g[i].tau0.
 * Return: 0; -errno of a failed file operation; -ENOENT when gnuplot cannot be run;
 * -EPROTO when gnuplot exits non-zero (its messages are on stderr).
 */
int plot_write(const char *dir, const struct report *r, const char *gnuplot);

/**
 * plot_run_gnuplot() - run @gnuplot @script with @dir as its working directory.
 * Return: 0; -errno (fork); -ENOENT when gnuplot cannot be run; -EPROTO when it exits non-zero.
 */
int plot_run_gnuplot(const char *gnuplot, const char *dir, const char *script);

#endif
