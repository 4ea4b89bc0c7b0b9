/*
 * inputrd.h - the record reader's inside, shared by input.c (options, the sample array,
 * raw samples) and inputcsv.c (CSV text): not a public interface (input.h is).
 */
#ifndef GB_INPUTRD_H
#define GB_INPUTRD_H

#include "analysis/rawguess.h"
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "analysis/input.h"

/* A read in progress. */
struct input_reader {
    const char *name;
    const struct input_options *opt;
    struct input_record *rec;
    char *err;
    size_t errsz;
    size_t cap;            /* entries allocated in the active array */
    size_t max;            /* bound on rec->n */
    bool counts_mode;      /* values still go to rec->counts */
    double mul, div;       /* deg/s = value * mul / div */
    uint64_t absurd;       /* values absurd for a rate (input.h), the first at: */
    uint64_t absurd_at;    /* its sample index (raw) or line (CSV) */
    double absurd_dps;     /* and its value, deg/s */
    double max_dps;        /* |rate| above it is absurd (options' max_dps or the default) */
    struct rawguess guess; /* raw s16, f64: another format's bytes? (rawguess.h) */
};

/** input_seterr() - a printf-style message into @err (@errsz bytes; NULL or 0: none). */
void input_seterr(char *err, size_t errsz, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/**
 * input_put_value() - one finite value in the file's unit into the record. Return: 0;
 * -EINVAL with *@why (a phrase that follows the quoted value); -EFBIG; -ENOMEM.
 */
int input_put_value(struct input_reader *rd, double v, const char **why);

/** input_put_missing() - one lost sample (AVAR_MISSING or NaN). Return: 0, -EFBIG, -ENOMEM. */
int input_put_missing(struct input_reader *rd);

/** input_stopped() - 0, or -EINTR with its message once the options' stop flag is set. */
int input_stopped(const struct input_reader *rd);

/**
 * inputcsv_read() - every line of @f as CSV (input.h's grammar) into @rd's record.
 * Return: 0 or -errno with the message in @rd's err.
 */
int inputcsv_read(struct input_reader *rd, FILE *f);

#endif
