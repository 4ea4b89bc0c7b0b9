/*
 * inputcsv.c - CSV text into a rate record (input.h's grammar): lines read through
 * core/infile.h's block reader (one fixed buffer, a block and a longest line), so a hostile
 * line costs no memory; the header, the column read or asked
 * for, missing values, decimal commas, the time column. Numbers go through
 * csvfield_number() (exact, strtod()'s double) and strtod() for the rest.
 */
#include "core/infile.h"
#include "analysis/inputrd.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/csvfield.h"
#include "core/infile.h"

#define QUOTE_MAX 32u  /* bytes of a bad field quoted in a message */
#define STEP_TOL  0.35 /* a time step within this many periods of a whole number */
#define NAMES_MAX 200u /* bytes of the header's name list in a message */
#define RATE_TOL  0.01 /* the time column's mean period within 1 % of 1 / rate */
#define HIST_K    8u   /* time steps of 1..HIST_K periods counted apart */

struct csv {
    struct infile_lines lr;           /* the file's lines, INPUT_LINE_MAX + a CR each */
    char *buf;                        /* the current line, in blk, NUL-terminated */
    size_t len;                       /* of the current line, line end removed */
    char sep;                         /* ';' ',' '\t', ' ' for runs of blanks, 0 not chosen yet */
    bool seen;                        /* a line other than a comment or blank line was seen */
    unsigned column;                  /* 1-based, 0 until chosen (the first data line) */
    unsigned tcol;                    /* the time column, 1-based, 0 none */
    double tscale;                    /* seconds per unit of the time column */
    unsigned hfields;                 /* fields of the header, 0 without one */
    unsigned nfields;                 /* fields of the first data line */
    bool have_t;                      /* t_prev holds the previous line's time */
    double t_prev;                    /* s */
    double t_first;                   /* s, the first line's */
    uint64_t periods;                 /* whole periods the steps span (gaps included) */
    uint64_t steps, hist[HIST_K + 1]; /* time steps, by periods 1..HIST_K and more */
    char names[NAMES_MAX];            /* the header's names for messages */
    char *hdr;                        /* a copy of the header line, NULL without one */
    char hsep;                        /* its separator */
    uint64_t first_line;              /* the first data line's number */
    uint64_t data_lines;              /* data lines read */
    uint64_t comma_lines;             /* of them, integer then digits: "1,5" split */
    size_t frac_len;                  /* the digits' length on all of them, 0 not yet,
                                         SIZE_MAX when it varies */
};

/* One field after another of a line (see input.h for the separator rules). */
struct fields {
    char *p;
    char sep;
    bool done;
};

/* ---- lines and fields
 * ---------------------------------------------------------------------------- */

/* @s quoted for a message: printable ASCII as is, other bytes \xHH, cut after QUOTE_MAX. */
static void quote(char *out, size_t outsz, const char *s, size_t len)
{
    size_t o = 0;

    for (size_t i = 0; i < len && i < QUOTE_MAX && o + 5 < outsz; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c >= 0x20 && c < 0x7f && c != '\'' && c != '\\')
            out[o++] = (char)c;
        else
            o += (size_t)snprintf(out + o, outsz - o, "\\x%02x", c);
    }
    if (len > QUOTE_MAX && o + 4 < outsz)
        o += (size_t)snprintf(out + o, outsz - o, "...");
    out[o] = '\0';
}

/* 1 a line in cs->buf (NUL-terminated, CR LF or LF removed), 0 end of file, -E2BIG, -EIO. */
static int read_line(struct csv *cs, uint64_t *bytes, bool *nul)
{
    size_t n;
    bool nl;
    int r = infile_lines_next(&cs->lr, &cs->buf, &n, &nl);

    *nul = false;
    if (r <= 0)
        return r;
    *bytes += n + nl;
    *nul = memchr(cs->buf, '\0', n) != NULL;
    if (n > 0 && cs->buf[n - 1] == '\r')
        cs->buf[--n] = '\0';
    if (n > INPUT_LINE_MAX)
        return -E2BIG;
    cs->len = n;
    return 1;
}

/* The next line: 1, 0 at the end, or an error with its message. */
static int next_line(struct input_reader *rd, struct csv *cs)
{
    struct input_record *rec = rd->rec;
    unsigned long long no = (unsigned long long)rec->lines + 1;
    bool nul;
    int r = read_line(cs, &rec->bytes, &nul);

    if (r == 0)
        return 0;
    rec->lines++;
    if (r == -EIO) {
        int e = errno ? errno : EIO;
        input_seterr(rd->err, rd->errsz, "%s:%llu: read error: %s", rd->name, no, strerror(e));
        return -EIO;
    }
    if (r == -E2BIG || nul) {
        input_seterr(rd->err, rd->errsz, "%s:%llu: %s", rd->name, no,
                     nul ? infile_nul_why(cs->buf, cs->len) : "line longer than 65536 bytes");
        return -EINVAL;
    }
    if (no == 1 && !strncmp(cs->buf, "\xef\xbb\xbf", 3)) { /* UTF-8 byte-order mark */
        cs->buf += 3;
        cs->len -= 3;
    }
    return 1;
}

static char pick_sep(const char *line)
{
    if (strchr(line, ';'))
        return ';';
    if (strchr(line, ','))
        return ',';
    if (strchr(line, '\t'))
        return '\t';
    return ' ';
}

static bool blank(char c)
{
    return c == ' ' || c == '\t';
}

/* The next field into @s, @len (trimmed of blanks); false after the last one. Plain loops:
 * fields are short, and a library call per field costs more than its bytes. */
static bool next_field(struct fields *it, char **s, size_t *len)
{
    char *p = it->p, *e;

    if (it->done)
        return false;
    if (it->sep == ' ') {
        while (blank(*p))
            p++;
        it->done = *p == '\0';
        for (e = p; *e && !blank(*e); e++)
            ;
        *s = p;
        *len = (size_t)(e - p);
        it->p = e;
        return !it->done;
    }
    for (e = p; *e && *e != it->sep; e++)
        ;
    it->done = *e == '\0';
    it->p = it->done ? e : e + 1;
    while (p < e && blank(*p))
        p++;
    while (e > p && blank(e[-1]))
        e--;
    *s = p;
    *len = (size_t)(e - p);
    return true;
}

/* Does the (non-blank-led) field begin with something strtod reads? */
static bool starts_number(const char *s, size_t len)
{
    char *end;

    if (len == 0)
        return false;
    (void)strtod(s, &end);
    return end > s;
}

static bool is_header(char *line, char sep, unsigned column)
{
    struct fields it = {line, sep, false};
    bool text = false, col_num = false;
    unsigned i = 0;
    char *s;
    size_t len;

    while (next_field(&it, &s, &len)) {
        bool num = starts_number(s, len) || csvfield_missing(s, len);
        text |= !num;
        if (++i == column)
            col_num = num;
    }
    return text && !col_num;
}

/* A whole field as a finite decimal number. -EINVAL with *why. */
static int parse_number(const char *s, bool integer, double *v, const char **why)
{
    char *end;

    errno = 0;
    *v = strtod(s, &end);
    if (end == s || *end != '\0')
        *why = "is not a number";
    else if (!isfinite(*v))
        *why = errno == ERANGE ? "is out of range" : "is not a finite number";
    else if (strpbrk(s, "xX"))
        *why = "is not a decimal number";
    else if (errno == ERANGE && integer) /* underflow: a tiny fraction, not 0 */
        *why = "is not an integer (unit LSB)";
    else
        return 0;
    return -EINVAL;
}

/* The field @s, @len NUL-terminated in @tmp (NUMBER_MAX bytes), a decimal comma made a
 * point when ',' is not the separator. NULL when it does not fit (it is no number). */
#define NUMBER_MAX 128u
static const char *number_text(const char *s, size_t len, char sep, char *tmp)
{
    if (len >= NUMBER_MAX)
        return NULL;
    if (sep != ',' && csvfield_decimal_comma(s, len, tmp))
        return tmp;
    memcpy(tmp, s, len);
    tmp[len] = '\0';
    return tmp;
}

/* Is the field a number (as the value column would read it) or a missing value? */
static bool numeric_field(const char *s, size_t len, char sep)
{
    char tmp[NUMBER_MAX];
    const char *t = number_text(s, len, sep, tmp), *why;
    double v;

    return csvfield_missing(s, len) || (t && parse_number(t, false, &v, &why) == 0);
}

/* The @k-th field (1-based) of @line split by @sep. */
static bool field_at(char *line, char sep, unsigned k, char **s, size_t *len)
{
    struct fields it = {line, sep, false};
    unsigned i = 0;

    while (next_field(&it, s, len))
        if (++i == k)
            return true;
    return false;
}

static bool name_is(const char *s, size_t len, const char *want)
{
    return strlen(want) == len && !strncmp(s, want, len);
}

/* A 1-based number in a --column / --time-column text, else 0. */
static unsigned spec_number(const char *spec)
{
    char *end;
    unsigned long v;

    if (!spec || !(*spec >= '0' && *spec <= '9'))
        return 0;
    v = strtoul(spec, &end, 10);
    return *end == '\0' && v <= INPUT_COLUMN_MAX ? (unsigned)v : 0;
}

/* A time column given by a header name (not a number, not "none"), else NULL. */
static const char *time_name_spec(const struct input_options *o)
{
    const char *t = o->time_column;
    return t && !spec_number(t) && strcmp(t, "none") ? t : NULL;
}

static void keep_name(char *dst, char *line, char sep, unsigned k)
{
    char *s;
    size_t len;

    dst[0] = '\0';
    if (!line || !k || !field_at(line, sep, k, &s, &len))
        return;
    len = len < INPUT_NAME_MAX - 1 ? len : INPUT_NAME_MAX - 1;
    memcpy(dst, s, len);
    dst[len] = '\0';
}

/* The header: the columns the options name, the time column, the names for messages. */
static int csv_header(struct input_reader *rd, struct csv *cs, char *line)
{
    const struct input_options *o = rd->opt;
    const char *tname = time_name_spec(o);
    struct fields it = {line, pick_sep(line), false};
    unsigned i = 0, tauto = 0;
    unsigned long long no = (unsigned long long)rd->rec->lines;
    char *s;
    size_t len;

    while (next_field(&it, &s, &len)) {
        i++;
        csvfield_name_add(cs->names, sizeof cs->names, i, s, len);
        if (o->column_name && !cs->column && name_is(s, len, o->column_name))
            cs->column = i;
        if (tname && !cs->tcol && name_is(s, len, tname))
            cs->tcol = i;
        if (!o->time_column && !tauto && csvfield_time_scale(s, len) > 0.0)
            tauto = i;
    }
    cs->hfields = i;
    if (o->column_name && !cs->column) {
        input_seterr(rd->err, rd->errsz, "%s:%llu: --column '%s' is not in the header (%s)",
                     rd->name, no, o->column_name, cs->names);
        return -EINVAL;
    }
    if (tname && !cs->tcol) {
        input_seterr(rd->err, rd->errsz, "%s:%llu: --time-column '%s' is not in the header (%s)",
                     rd->name, no, tname, cs->names);
        return -EINVAL;
    }
    if (tauto && tauto != cs->column)
        cs->tcol = tauto;
    cs->hdr = strdup(line);
    if (!cs->hdr)
        return -ENOMEM;
    cs->hsep = pick_sep(line);
    if (cs->tcol && field_at(cs->hdr, cs->hsep, cs->tcol, &s, &len) &&
        csvfield_time_scale(s, len) > 0.0)
        cs->tscale = csvfield_time_scale(s, len);
    return 0;
}

/* Several numeric columns and none chosen: the message (with a decimal-comma hint). */
static int ambiguous(struct input_reader *rd, const struct csv *cs, unsigned num, char *line)
{
    char cols[NAMES_MAX + 32];
    char *s;
    size_t len;
    bool comma = cs->sep == ',' && cs->nfields == 2 && field_at(line, ',', 2, &s, &len) &&
                 csvfield_digits(s, len);

    if (cs->hfields)
        snprintf(cols, sizeof cols, "%s", cs->names);
    else
        snprintf(cols, sizeof cols, "no header: columns 1 to %u", cs->nfields);
    input_seterr(rd->err, rd->errsz,
                 "%s:%llu: %u numeric columns and no --column: give --column K or a header name "
                 "(%s)%s",
                 rd->name, (unsigned long long)rd->rec->lines, num, cols,
                 comma ? "; if ',' is a decimal comma, write '.' or separate the fields with ';'"
                       : "");
    return -EINVAL;
}

/* The first data line: the column read when none was given (the only numeric one). */
static int csv_first(struct input_reader *rd, struct csv *cs, char *line)
{
    const struct input_options *o = rd->opt;
    struct fields it = {line, cs->sep, false};
    unsigned i = 0, num = 0, pick = 0;
    char *s;
    size_t len;

    cs->first_line = rd->rec->lines;
    while (next_field(&it, &s, &len)) {
        i++;
        if (i != cs->tcol && numeric_field(s, len, cs->sep) && num++ == 0)
            pick = i;
    }
    cs->nfields = i;
    if ((o->column_name || time_name_spec(o)) && !cs->hfields) {
        input_seterr(rd->err, rd->errsz,
                     "%s:%llu: --%s '%s' names a header field, and the file has no "
                     "header (its first line is data)",
                     rd->name, (unsigned long long)rd->rec->lines,
                     o->column_name ? "column" : "time-column",
                     o->column_name ? o->column_name : o->time_column);
        return -EINVAL;
    }
    if (!cs->column && num != 1)
        return ambiguous(rd, cs, num, line);
    if (!cs->column)
        cs->column = pick;
    if (cs->tcol == cs->column) {
        input_seterr(rd->err, rd->errsz,
                     "%s: the time column and the rate column are both column %u", rd->name,
                     cs->column);
        return -EINVAL;
    }
    rd->rec->column = cs->column;
    rd->rec->time_column = cs->tcol;
    keep_name(rd->rec->column_name, cs->hdr, cs->hsep, cs->column);
    keep_name(rd->rec->time_name, cs->hdr, cs->hsep, cs->tcol);
    return 0;
}

static int csv_fail(struct input_reader *rd, const struct csv *cs, int r, const char *s, size_t len,
                    const char *why)
{
    unsigned long long no = (unsigned long long)rd->rec->lines;
    char q[QUOTE_MAX * 4 + 8];

    if (r == -EFBIG) {
        input_seterr(rd->err, rd->errsz, "%s:%llu: more than %zu samples", rd->name, no, rd->max);
    } else if (r == -ENOMEM) {
        input_seterr(rd->err, rd->errsz, "%s:%llu: out of memory after %zu samples", rd->name, no,
                     rd->rec->n);
    } else {
        quote(q, sizeof q, s, len);
        input_seterr(rd->err, rd->errsz, "%s:%llu: column %u: '%s' %s", rd->name, no, cs->column, q,
                     why);
    }
    return r;
}

/* ',' files: what a decimal comma read as two fields looks like (input.h). */
static int comma_check(struct input_reader *rd, struct csv *cs, unsigned nf, const char *s,
                       size_t len, const char *ns, size_t nlen)
{
    static const char fix[] = "write '.' for the decimal point or separate the fields with ';'";
    unsigned long long no = (unsigned long long)rd->rec->lines;
    size_t sign = len > 0 && (s[0] == '-' || s[0] == '+');

    if (cs->sep != ',')
        return 0;
    cs->data_lines++;
    if (csvfield_digits(s + sign, len - sign) && ns && csvfield_digits(ns, nlen)) {
        cs->comma_lines++;
        cs->frac_len = !cs->frac_len || cs->frac_len == nlen ? nlen : SIZE_MAX;
    }
    if (cs->hfields && nf > cs->hfields)
        input_seterr(rd->err, rd->errsz,
                     "%s:%llu: %u fields but the header has %u: a decimal comma? %s", rd->name, no,
                     nf, cs->hfields, fix);
    else if (nf != cs->nfields)
        input_seterr(rd->err, rd->errsz,
                     "%s:%llu: %u fields but line %llu has %u: a decimal comma? %s", rd->name, no,
                     nf, (unsigned long long)cs->first_line, cs->nfields, fix);
    else if (csvfield_digits(s + sign, len - sign) && ns && nlen >= 2 && ns[0] == '0' &&
             csvfield_digits(ns, nlen))
        input_seterr(
            rd->err, rd->errsz,
            "%s:%llu: '%.*s,%.*s' looks like a number with a decimal comma (columns %u and "
            "%u): %s",
            rd->name, no, (int)len, s, (int)nlen, ns, cs->column, cs->column + 1, fix);
    else
        return 0;
    return -EINVAL;
}

/* "time column K 'NAME'" for messages. */
static const char *tlabel(const struct input_reader *rd, const struct csv *cs, char *buf,
                          size_t size)
{
    if (rd->rec->time_name[0])
        snprintf(buf, size, "time column %u '%s'", cs->tcol, rd->rec->time_name);
    else
        snprintf(buf, size, "time column %u", cs->tcol);
    return buf;
}

/* A step of @k periods (@dt s): -EINVAL with the message when it is not a whole number. */
static int step_check(struct input_reader *rd, const struct csv *cs, double t, double dt, double k)
{
    unsigned long long no = (unsigned long long)rd->rec->lines;
    double hz = rd->opt->rate_hz;
    char lb[INPUT_NAME_MAX + 32];

    if (dt > 0.0 && k <= (double)INPUT_GAP_MAX + 1.0 && round(k) >= 1.0 &&
        fabs(k - round(k)) <= STEP_TOL)
        return 0; /* every line: no message to word */
    tlabel(rd, cs, lb, sizeof lb);
    if (!(dt > 0.0))
        input_seterr(rd->err, rd->errsz, "%s:%llu: %s: %.9g s after %.9g s: time does not increase",
                     rd->name, no, lb, t, cs->t_prev);
    else if (k > (double)INPUT_GAP_MAX + 1.0)
        input_seterr(
            rd->err, rd->errsz,
            "%s:%llu: %s: time jumps by %.6g s (%.4g periods of --rate %g Hz): more than %u "
            "lost samples at once (a clock reset?)",
            rd->name, no, lb, dt, k, hz, INPUT_GAP_MAX);
    else if (round(k) < 1.0 || fabs(k - round(k)) > STEP_TOL)
        input_seterr(
            rd->err, rd->errsz,
            "%s:%llu: %s: a step of %.6g s is %.3g periods of --rate %g Hz (%.6g s): the rate "
            "contradicts the time column, or its steps jitter by more than 0.35 of a period",
            rd->name, no, lb, dt, k, hz, 1.0 / hz);
    else
        return 0;
    return -EINVAL;
}

/* The time column of a data line: lost samples for a gap, errors for the rest. */
static int csv_time(struct input_reader *rd, struct csv *cs, char *ts, size_t tlen)
{
    unsigned long long no = (unsigned long long)rd->rec->lines;
    char lb[INPUT_NAME_MAX + 32], q[QUOTE_MAX * 4 + 8], tmp[NUMBER_MAX];
    const char *why = "is not a number", *txt;
    double t, k;
    int r;

    if (!ts || csvfield_missing(ts, tlen)) {
        tlabel(rd, cs, lb, sizeof lb);
        input_seterr(rd->err, rd->errsz, "%s:%llu: %s is %s: the sample cannot be placed", rd->name,
                     no, lb, ts ? "empty" : "missing");
        return -EINVAL;
    }
    txt = csvfield_number(ts, tlen, cs->sep != ',', &t) ? ts : number_text(ts, tlen, cs->sep, tmp);
    if (!txt || (txt != ts && parse_number(txt, false, &t, &why))) {
        tlabel(rd, cs, lb, sizeof lb);
        quote(q, sizeof q, ts, tlen);
        input_seterr(rd->err, rd->errsz,
                     "%s:%llu: %s: '%s' %s (seconds expected; --time-column none reads the lines "
                     "as they are)",
                     rd->name, no, lb, q, why);
        return -EINVAL;
    }
    t *= cs->tscale;
    if (!cs->have_t) {
        cs->have_t = true;
        cs->t_prev = cs->t_first = t;
        return 0;
    }
    k = (t - cs->t_prev) * rd->opt->rate_hz;
    if ((r = step_check(rd, cs, t, t - cs->t_prev, k)) != 0)
        return r;
    cs->steps++;
    cs->periods += (uint64_t)llround(k);
    cs->hist[k < HIST_K + 0.5 ? (size_t)llround(k) - 1 : HIST_K]++;
    rd->rec->time_gaps += k > 1.5;
    for (long long j = llround(k); j > 1; j--)
        if ((r = input_put_missing(rd)) != 0)
            return csv_fail(rd, cs, r, "", 0, "");
    cs->t_prev = t;
    return 0;
}

/* The chosen column of a data line into the record (and its time, with a time column). */
static int csv_value(struct input_reader *rd, struct csv *cs, char *line)
{
    struct fields it = {line, cs->sep, false};
    unsigned i = 0;
    char *s = NULL, *ns = NULL, *ts = NULL, *f, tmp[NUMBER_MAX];
    size_t len = 0, nlen = 0, tlen = 0, fl;
    const char *why = "is not a number", *txt;
    double v;
    int r;

    while (next_field(&it, &f, &fl)) {
        if (++i == cs->column) {
            s = f;
            len = fl;
        } else if (i == cs->column + 1) {
            ns = f;
            nlen = fl;
        }
        if (i == cs->tcol) {
            ts = f;
            tlen = fl;
        }
    }
    if (!s) {
        input_seterr(rd->err, rd->errsz, "%s:%llu: column %u missing (the line has %u field%s)",
                     rd->name, (unsigned long long)rd->rec->lines, cs->column, i,
                     i == 1 ? "" : "s");
        return -EINVAL;
    }
    if ((r = comma_check(rd, cs, i, s, len, ns, nlen)) != 0)
        return r;
    if (cs->tcol && rd->opt->rate_hz > 0.0 && (r = csv_time(rd, cs, ts, tlen)) != 0)
        return r;
    if (csvfield_number(s, len, cs->sep != ',', &v)) /* the common case: exact, no strtod */
        return (r = input_put_value(rd, v, &why)) ? csv_fail(rd, cs, r, s, len, why) : 0;
    if (csvfield_missing(s, len)) {
        rd->rec->missing_values++;
        return (r = input_put_missing(rd)) ? csv_fail(rd, cs, r, s, len, why) : 0;
    }
    txt = number_text(s, len, cs->sep, tmp);
    r = txt ? parse_number(txt, rd->opt->unit == INPUT_LSB, &v, &why) : -EINVAL;
    if (r == 0)
        r = input_put_value(rd, v, &why);
    return r ? csv_fail(rd, cs, r, s, len, why) : 0;
}

static int csv_line(struct input_reader *rd, struct csv *cs)
{
    char *p = cs->buf + strspn(cs->buf, " \t");
    int r;

    if (*p == '\0' || *p == '#') {
        rd->rec->skipped++;
        return 0;
    }
    if (!cs->seen) {
        cs->seen = true;
        if (is_header(p, pick_sep(p), cs->column)) {
            rd->rec->skipped++;
            rd->rec->header_line = rd->rec->lines;
            return csv_header(rd, cs, p);
        }
    }
    if (!cs->sep) { /* fixed by the first data line */
        cs->sep = pick_sep(p);
        if ((r = csv_first(rd, cs, p)) != 0)
            return r;
    }
    return csv_value(rd, cs, p);
}

/* After the last line: a rate most time steps contradict; a record of lost samples only. */
static int csv_end(struct input_reader *rd, const struct csv *cs)
{
    char lb[INPUT_NAME_MAX + 32];
    size_t mode = 0;

    for (size_t j = 1; j <= HIST_K; j++)
        if (cs->hist[j] > cs->hist[mode])
            mode = j;
    if (cs->steps >= 2 && cs->hist[0] * 2 < cs->steps) {
        input_seterr(rd->err, rd->errsz,
                     "%s: --rate %g Hz contradicts %s: %llu of %llu time steps are one period "
                     "(%.6g s), most are %s%zu periods (about %.6g Hz)",
                     rd->name, rd->opt->rate_hz, tlabel(rd, cs, lb, sizeof lb),
                     (unsigned long long)cs->hist[0], (unsigned long long)cs->steps,
                     1.0 / rd->opt->rate_hz, mode == HIST_K ? "more than " : "", mode + 1,
                     rd->opt->rate_hz / (double)(mode + 1));
        return -EINVAL;
    }
    if (cs->data_lines >= 2 && cs->comma_lines == cs->data_lines && cs->frac_len >= 2 &&
        cs->frac_len != SIZE_MAX) {
        input_seterr(rd->err, rd->errsz,
                     "%s: every line's columns %u and %u read like one number with a decimal "
                     "comma (an integer, then always %zu digits): write '.' for the decimal "
                     "point or separate the fields with ';'",
                     rd->name, cs->column, cs->column + 1, cs->frac_len);
        return -EINVAL;
    }
    if (cs->periods > 0) { /* the mean period: the rate within RATE_TOL */
        double mean = (cs->t_prev - cs->t_first) / (double)cs->periods;
        if (fabs(mean * rd->opt->rate_hz - 1.0) > RATE_TOL) {
            input_seterr(rd->err, rd->errsz,
                         "%s: --rate %g Hz contradicts %s: its %llu steps average %.9g s (%.9g "
                         "Hz), more than 1 %% from 1 / rate",
                         rd->name, rd->opt->rate_hz, tlabel(rd, cs, lb, sizeof lb),
                         (unsigned long long)cs->steps, mean, 1.0 / mean);
            return -EINVAL;
        }
    }
    if (rd->rec->n > 0 && rd->rec->missing == rd->rec->n) {
        input_seterr(rd->err, rd->errsz, "%s: no samples, only %llu missing values", rd->name,
                     (unsigned long long)rd->rec->n);
        return -ENODATA;
    }
    return 0;
}

int inputcsv_read(struct input_reader *rd, FILE *f)
{
    struct csv cs = {.column = rd->opt->column, .tscale = 1.0};
    int r;

    if (rd->opt->time_column && strcmp(rd->opt->time_column, "none"))
        cs.tcol = spec_number(rd->opt->time_column);
    if (infile_lines_open(&cs.lr, f, INPUT_LINE_MAX + 1) != 0) {
        input_seterr(rd->err, rd->errsz, "%s: out of memory", rd->name);
        return -ENOMEM;
    }
    while ((r = next_line(rd, &cs)) > 0) {
        if ((r = input_stopped(rd)) != 0 || (r = csv_line(rd, &cs)) != 0)
            break;
    }
    if (r == -ENOMEM && !(rd->err && rd->err[0]))
        input_seterr(rd->err, rd->errsz, "%s: out of memory", rd->name);
    if (r == 0)
        r = csv_end(rd, &cs);
    infile_lines_close(&cs.lr);
    free(cs.hdr);
    return r;
}
