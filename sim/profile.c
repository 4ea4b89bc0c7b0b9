/*
 * profile.c - true-rate profiles: parser and generator (see profile.h).
 */
#include "sim/profile.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/infile.h"
#include "core/units.h"

#define QTY_MAX   96 /* longest "NUMBER UNIT" quoted and handed to unit_parse */
#define QUOTE_MAX 40 /* bytes of offending text quoted in a message */

enum profile_type { PROFILE_ZERO, PROFILE_CONSTANT, PROFILE_SINE, PROFILE_STEPS, PROFILE_FILE };

static const char *const type_name[] = {
    [PROFILE_ZERO] = "zero",   [PROFILE_CONSTANT] = "constant", [PROFILE_SINE] = "sine",
    [PROFILE_STEPS] = "steps", [PROFILE_FILE] = "file",
};

struct profile {
    enum profile_type type;
    double rate;      /* constant: the rate; sine: the amplitude (deg/s) */
    double freq_hz;   /* sine */
    double phase_deg; /* sine, as written (canonical deg) */
    double phase_rad; /* sine */
    size_t n;         /* steps: steps; file: points */
    double *t;        /* steps: start times s_i; file: point times (s), increasing */
    double *v;        /* rates (deg/s) */
    double *d;        /* steps: durations (s), for profile_describe() */
    char *path;       /* file: the path opened */
};

/* ---- messages --------------------------------------------------------------------- */

static int fail(char *err, size_t errsz, int rc, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static int fail(char *err, size_t errsz, int rc, const char *fmt, ...)
{
    va_list ap;

    if (err && errsz > 0) {
        va_start(ap, fmt);
        vsnprintf(err, errsz, fmt, ap);
        va_end(ap);
    }
    return rc;
}

static int is_blank(char c)
{
    return c == ' ' || c == '\t';
}

static const char *skip_blank(const char *p)
{
    while (is_blank(*p))
        p++;
    return p;
}

/* Length of the word at @p: up to a blank, a comma or the end, at most QUOTE_MAX. */
static int word_len(const char *p)
{
    int n = 0;
    while (p[n] && !is_blank(p[n]) && p[n] != ',' && n < QUOTE_MAX)
        n++;
    return n;
}

/* ---- the text grammar ------------------------------------------------------------- */

/*
 * One "NUMBER UNIT" at *@pp (leading blanks skipped): the number as strtod reads it, then
 * the unit, one word up to a blank, a comma or the end. On success *@pp points after it.
 */
static int parse_qty(const char **pp, enum unit_kind kind, const char *what, double *out, char *err,
                     size_t errsz)
{
    const char *start = skip_blank(*pp), *unit, *end;
    char buf[QTY_MAX];
    const char *why = "invalid";
    char *e;
    size_t len;
    int rc;

    (void)strtod(start, &e);
    if (e == start) {
        if (*start == '\0')
            return fail(err, errsz, -EINVAL, "%s missing; write e.g. %s", what,
                        kind == UNIT_FREQ    ? "0.5 Hz"
                        : kind == UNIT_TIME  ? "10 s"
                        : kind == UNIT_ANGLE ? "90 deg"
                                             : "10 deg/s");
        return fail(err, errsz, -EINVAL, "%s: expected a number and a unit, found '%.*s'", what,
                    word_len(start), start);
    }
    unit = skip_blank(e);
    end = unit;
    while (*end && !is_blank(*end) && *end != ',')
        end++;
    if (end == unit) /* no unit: quote the number alone */
        end = e;
    len = (size_t)(end - start);
    if (len >= sizeof buf)
        return fail(err, errsz, -EINVAL, "%s '%.*s...': too long", what, QUOTE_MAX, start);
    memcpy(buf, start, len);
    buf[len] = '\0';
    rc = unit_parse(buf, kind, out, &why);
    if (rc != 0)
        return fail(err, errsz, -EINVAL, "%s '%s': %s", what, buf, why);
    *pp = end;
    return 0;
}

/* The end of the text must follow at *@p (after blanks). */
static int expect_end(const char *p, const char *kind, char *err, size_t errsz)
{
    p = skip_blank(p);
    if (*p)
        return fail(err, errsz, -EINVAL, "%s: unexpected '%.*s'", kind, QUOTE_MAX, p);
    return 0;
}

/* Append (t, v, d) to the arrays of @p, growing them; *@cap is their capacity. */
static int push(struct profile *p, size_t *cap, double t, double v, double d)
{
    if (p->n == *cap) {
        size_t nc = *cap ? 2 * *cap : 16;
        double *nt, *nv, *nd;
        nt = realloc(p->t, nc * sizeof *nt);
        if (!nt)
            return -ENOMEM;
        p->t = nt;
        nv = realloc(p->v, nc * sizeof *nv);
        if (!nv)
            return -ENOMEM;
        p->v = nv;
        nd = realloc(p->d, nc * sizeof *nd);
        if (!nd)
            return -ENOMEM;
        p->d = nd;
        *cap = nc;
    }
    p->t[p->n] = t;
    p->v[p->n] = v;
    p->d[p->n] = d;
    p->n++;
    return 0;
}

static int parse_constant(const char *p, struct profile *pr, char *err, size_t errsz)
{
    int rc = parse_qty(&p, UNIT_RATE, "constant: rate", &pr->rate, err, errsz);
    return rc ? rc : expect_end(p, "constant", err, errsz);
}

static int parse_sine(const char *p, struct profile *pr, char *err, size_t errsz)
{
    const char *f_at;
    int rc = parse_qty(&p, UNIT_RATE, "sine: amplitude", &pr->rate, err, errsz);

    if (rc)
        return rc;
    f_at = skip_blank(p);
    rc = parse_qty(&p, UNIT_FREQ, "sine: frequency", &pr->freq_hz, err, errsz);
    if (rc)
        return rc;
    if (!(pr->freq_hz > 0.0))
        return fail(err, errsz, -EINVAL, "sine: frequency '%.*s' must be > 0", (int)(p - f_at),
                    f_at);
    p = skip_blank(p);
    if (strncmp(p, "phase", 5) == 0 && (p[5] == '\0' || is_blank(p[5]))) {
        p += 5;
        rc = parse_qty(&p, UNIT_ANGLE, "sine: phase", &pr->phase_deg, err, errsz);
        if (rc)
            return rc;
        pr->phase_rad = pr->phase_deg * (M_PI / 180.0);
    }
    return expect_end(p, "sine", err, errsz);
}

static int parse_steps(const char *p, struct profile *pr, char *err, size_t errsz)
{
    size_t cap = 0;
    double s = 0.0;

    for (;;) {
        char what_r[48], what_d[48];
        const char *d_at;
        double r, d;
        int rc;

        snprintf(what_r, sizeof what_r, "steps: step %zu rate", pr->n + 1);
        snprintf(what_d, sizeof what_d, "steps: step %zu duration", pr->n + 1);
        rc = parse_qty(&p, UNIT_RATE, what_r, &r, err, errsz);
        if (rc)
            return rc;
        d_at = skip_blank(p);
        rc = parse_qty(&p, UNIT_TIME, what_d, &d, err, errsz);
        if (rc)
            return rc;
        if (!(d > 0.0))
            return fail(err, errsz, -EINVAL, "%s '%.*s' must be > 0", what_d, (int)(p - d_at),
                        d_at);
        rc = push(pr, &cap, s, r, d);
        if (rc)
            return fail(err, errsz, rc, "steps: out of memory");
        s += d;
        if (!isfinite(s))
            return fail(err, errsz, -EINVAL, "steps: the total duration overflows");
        p = skip_blank(p);
        if (*p == '\0')
            return 0;
        if (*p != ',')
            return fail(err, errsz, -EINVAL, "steps: expected ',' or the end, found '%.*s'",
                        QUOTE_MAX, p);
        p++;
        if (*skip_blank(p) == '\0')
            return fail(err, errsz, -EINVAL, "steps: nothing after the last ','");
    }
}

/* ---- the CSV file ----------------------------------------------------------------- */

/* A finite number at *@pp (blanks skipped before and after); *@pp after it. */
static int csv_number(const char **pp, double *x)
{
    const char *p = skip_blank(*pp);
    char *e;

    errno = 0;
    *x = strtod(p, &e);
    if (e == p)
        return -EINVAL;
    if (errno == ERANGE || !isfinite(*x))
        return -ERANGE;
    *pp = skip_blank(e);
    return 0;
}

/* Parse one CSV line (comment and line end already cut). 1 point, 0 header, < 0 error. */
static int csv_line(const char *line, const char *path, size_t lineno, struct profile *pr,
                    size_t *cap, int *header_ok, char *err, size_t errsz)
{
    const char *p = line;
    double t, v;
    int rc;

    rc = csv_number(&p, &t);
    if (rc == -EINVAL && *header_ok) {
        *header_ok = 0;
        return 0;
    }
    *header_ok = 0;
    if (rc == -ERANGE)
        return fail(err, errsz, -EINVAL, "%s:%zu: time '%.*s' is not a finite number", path, lineno,
                    word_len(skip_blank(line)), skip_blank(line));
    if (rc || *p != ',')
        return fail(err, errsz, -EINVAL, "%s:%zu: expected time_s,rate_dps, found '%.*s'", path,
                    lineno, QUOTE_MAX, line);
    p++;
    {
        const char *v_at = skip_blank(p);
        rc = csv_number(&p, &v);
        if (rc == -ERANGE)
            return fail(err, errsz, -EINVAL, "%s:%zu: rate '%.*s' is not a finite number", path,
                        lineno, word_len(v_at), v_at);
        if (rc || *p != '\0')
            return fail(err, errsz, -EINVAL, "%s:%zu: expected time_s,rate_dps, found '%.*s'", path,
                        lineno, QUOTE_MAX, line);
    }
    if (pr->n > 0 && !(t > pr->t[pr->n - 1]))
        return fail(err, errsz, -EINVAL,
                    "%s:%zu: time %.17g s is not after the previous point's %.17g s", path, lineno,
                    t, pr->t[pr->n - 1]);
    rc = push(pr, cap, t, v, 0.0);
    if (rc)
        return fail(err, errsz, rc, "%s: out of memory", path);
    return 1;
}

static int load_csv(FILE *f, const char *path, struct profile *pr, char *err, size_t errsz)
{
    char line[PROFILE_LINE_MAX + 2]; /* a line, its '\n', a NUL */
    size_t lineno = 0, cap = 0, n;
    int header_ok = 1, rc = 0, got;

    while ((got = infile_line(f, line, sizeof line, &n)) == 1) {
        char *c;

        lineno++;
        if (strlen(line) != n) {
            rc = fail(err, errsz, -EINVAL, "%s:%zu: %s", path, lineno, infile_nul_why(line, n));
            break;
        }
        c = strchr(line, '#');
        if (c)
            *c = '\0';
        n = strlen(line);
        while (n > 0 && (line[n - 1] == '\n' || line[n - 1] == '\r' || is_blank(line[n - 1])))
            line[--n] = '\0';
        if (*skip_blank(line) == '\0')
            continue;
        rc = csv_line(line, path, lineno, pr, &cap, &header_ok, err, errsz);
        if (rc < 0)
            break;
        rc = 0;
    }
    if (rc == 0 && got == -E2BIG)
        rc = fail(err, errsz, -EINVAL, "%s:%zu: line longer than %d bytes; not a profile", path,
                  lineno + 1, PROFILE_LINE_MAX);
    if (rc == 0 && got == -EIO) {
        int e = errno ? errno : EIO;
        rc = fail(err, errsz, -e, "%s: cannot read: %s", path, strerror(e));
    }
    if (rc == 0 && pr->n == 0)
        rc = fail(err, errsz, -EINVAL, "%s: no points (want time_s,rate_dps lines)", path);
    return rc;
}

static int parse_file(const char *p, const char *base_dir, struct profile *pr, char *err,
                      size_t errsz)
{
    size_t len, blen = 0;
    FILE *f;
    int rc;

    p = skip_blank(p);
    len = strlen(p);
    while (len > 0 && is_blank(p[len - 1]))
        len--;
    if (len > 0 && p[0] == '"') {
        if (len < 2 || p[len - 1] != '"')
            return fail(err, errsz, -EINVAL, "file: no closing '\"' in '%.*s'", (int)len, p);
        p++;
        len -= 2;
    }
    if (len == 0)
        return fail(err, errsz, -EINVAL, "file: missing path; write e.g. file turntable.csv");
    if (memchr(p, '"', len))
        return fail(err, errsz, -EINVAL, "file: stray '\"' in path '%.*s'", (int)len, p);
    if (p[0] != '/' && base_dir && base_dir[0])
        blen = strlen(base_dir);
    pr->path = malloc(blen + 1 + len + 1);
    if (!pr->path)
        return fail(err, errsz, -ENOMEM, "file: out of memory");
    if (blen) {
        memcpy(pr->path, base_dir, blen);
        if (base_dir[blen - 1] != '/')
            pr->path[blen++] = '/';
    }
    memcpy(pr->path + blen, p, len);
    pr->path[blen + len] = '\0';

    if ((rc = infile_open(pr->path, &f)) != 0)
        return fail(err, errsz, rc, "file: cannot open '%s': %s", pr->path,
                    infile_strerror(pr->path, rc));
    errno = 0;
    rc = load_csv(f, pr->path, pr, err, errsz);
    fclose(f);
    return rc;
}

/* ---- the API ---------------------------------------------------------------------- */

int profile_parse(const char *text, const char *base_dir, struct profile **out, char *err,
                  size_t errsz)
{
    struct profile *pr;
    const char *p, *w;
    size_t wl;
    int rc = -EINVAL;

    if (err && errsz > 0)
        err[0] = '\0';
    if (!out)
        return fail(err, errsz, -EINVAL, "no output profile");
    pr = calloc(1, sizeof *pr);
    if (!pr)
        return fail(err, errsz, -ENOMEM, "out of memory");
    p = skip_blank(text ? text : "");
    w = p;
    while (*p && !is_blank(*p))
        p++;
    wl = (size_t)(p - w);
    if (wl == 0 || (wl == 4 && strncmp(w, "zero", 4) == 0)) {
        pr->type = PROFILE_ZERO;
        rc = expect_end(p, "zero", err, errsz);
    } else if (wl == 8 && strncmp(w, "constant", 8) == 0) {
        pr->type = PROFILE_CONSTANT;
        rc = parse_constant(p, pr, err, errsz);
    } else if (wl == 4 && strncmp(w, "sine", 4) == 0) {
        pr->type = PROFILE_SINE;
        rc = parse_sine(p, pr, err, errsz);
    } else if (wl == 5 && strncmp(w, "steps", 5) == 0) {
        pr->type = PROFILE_STEPS;
        rc = parse_steps(p, pr, err, errsz);
    } else if (wl == 4 && strncmp(w, "file", 4) == 0) {
        pr->type = PROFILE_FILE;
        rc = parse_file(p, base_dir, pr, err, errsz);
    } else {
        rc = fail(err, errsz, -EINVAL,
                  "unknown profile kind '%.*s' (want zero, constant, sine, steps or file)",
                  wl > QUOTE_MAX ? QUOTE_MAX : (int)wl, w);
    }
    if (rc) {
        profile_destroy(pr);
        return rc;
    }
    if (err && errsz > 0)
        err[0] = '\0';
    *out = pr;
    return 0;
}

/* The largest i with t[i] <= x, or 0 when x < t[0] (n >= 1, t increasing, x not NaN). */
static size_t find_segment(const double *t, size_t n, double x)
{
    size_t lo = 0, hi = n; /* t[lo] <= x < t[hi], t[n] = +inf */

    if (x < t[0])
        return 0;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (t[mid] <= x)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

double profile_rate(const struct profile *p, double t_s)
{
    size_t i;

    if (!p)
        return 0.0;
    switch (p->type) {
    case PROFILE_ZERO:
        return 0.0;
    case PROFILE_CONSTANT:
        return p->rate;
    case PROFILE_SINE: {
        double x = p->freq_hz * t_s;
        return p->rate * sin(2.0 * M_PI * (x - floor(x)) + p->phase_rad);
    }
    case PROFILE_STEPS:
        if (isnan(t_s))
            return t_s;
        return p->v[find_segment(p->t, p->n, t_s)];
    case PROFILE_FILE:
        if (isnan(t_s))
            return t_s;
        if (t_s <= p->t[0])
            return p->v[0];
        i = find_segment(p->t, p->n, t_s);
        if (i + 1 >= p->n)
            return p->v[p->n - 1];
        return p->v[i] + (p->v[i + 1] - p->v[i]) * ((t_s - p->t[i]) / (p->t[i + 1] - p->t[i]));
    }
    return 0.0;
}

double profile_sample(const struct profile *p, uint64_t k, double tau0_s)
{
    return profile_rate(p, (double)k * tau0_s);
}

const char *profile_kind(const struct profile *p)
{
    return type_name[p ? p->type : PROFILE_ZERO];
}

/* Shortest of %.15g / %.17g that reads back as @x. */
static void fmt_num(char buf[32], double x)
{
    snprintf(buf, 32, "%.15g", x);
    if (strtod(buf, NULL) != x)
        snprintf(buf, 32, "%.17g", x);
}

int profile_describe(const struct profile *p, char *buf, size_t size)
{
    char a[32], b[32], c[32];
    size_t used = 0;
    int n;

    if (!p)
        return snprintf(buf, size, "zero");
    switch (p->type) {
    case PROFILE_CONSTANT:
        fmt_num(a, p->rate);
        return snprintf(buf, size, "constant %s deg/s", a);
    case PROFILE_SINE:
        fmt_num(a, p->rate);
        fmt_num(b, p->freq_hz);
        if (p->phase_deg == 0.0)
            return snprintf(buf, size, "sine %s deg/s %s Hz", a, b);
        fmt_num(c, p->phase_deg);
        return snprintf(buf, size, "sine %s deg/s %s Hz phase %s deg", a, b, c);
    case PROFILE_STEPS:
        n = snprintf(buf, size, "steps");
        for (size_t i = 0; i < p->n && n >= 0; i++) {
            int m;
            used = (size_t)n < size ? (size_t)n : size;
            fmt_num(a, p->v[i]);
            fmt_num(b, p->d[i]);
            m = snprintf(buf ? buf + used : NULL, buf ? size - used : 0, "%s %s deg/s %s s",
                         i ? "," : "", a, b);
            n = m < 0 ? m : n + m;
        }
        return n;
    case PROFILE_FILE:
        fmt_num(a, p->t[0]);
        fmt_num(b, p->t[p->n - 1]);
        return snprintf(buf, size, "file %s (%zu point%s, %s s to %s s)", p->path, p->n,
                        p->n == 1 ? "" : "s", a, b);
    case PROFILE_ZERO:
        break;
    }
    return snprintf(buf, size, "zero");
}

void profile_destroy(struct profile *p)
{
    if (!p)
        return;
    free(p->t);
    free(p->v);
    free(p->d);
    free(p->path);
    free(p);
}
