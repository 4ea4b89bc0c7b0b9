/*
 * csvfield.c - CSV field meanings for the record reader (csvfield.h).
 */
#include "analysis/csvfield.h"

#include <float.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#define NAME_QUOTE 24u /* bytes of a header name quoted in a list */

static bool is_digit(char c)
{
    return c >= '0' && c <= '9';
}

static bool same(const char *s, size_t len, const char *word)
{
    return strlen(word) == len && strncasecmp(s, word, len) == 0;
}

bool csvfield_missing(const char *s, size_t len)
{
    if (len > 0 && (is_digit(s[0]) || s[0] == '.' || s[0] == '+'))
        return false; /* a number's start: no token below begins so */
    return len == 0 || same(s, len, "nan") || same(s, len, "-nan") || same(s, len, "na") ||
           same(s, len, "n/a") || same(s, len, "null");
}

double csvfield_time_scale(const char *s, size_t len)
{
    static const char *const bases[] = {"timestamp", "time", "t"};
    static const struct {
        const char *unit;
        double scale;
    } units[] = {{"", 1.0}, {"s", 1.0}, {"sec", 1.0}, {"ms", 1e-3}, {"us", 1e-6}};
    size_t b = 0;

    for (size_t i = 0; i < sizeof bases / sizeof bases[0] && !b; i++) {
        size_t n = strlen(bases[i]);
        if (len >= n && strncasecmp(s, bases[i], n) == 0 && (len == n || strchr("_ ([", s[n])))
            b = n;
    }
    if (!b)
        return 0.0;
    s += b;
    len -= b;
    while (len > 0 && strchr("_ ([", *s)) { /* "time [s]", "t_ms", "time (s)" */
        s++;
        len--;
    }
    while (len > 0 && strchr(" )]", s[len - 1]))
        len--;
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
        if (same(s, len, units[i].unit))
            return units[i].scale;
    return 0.0;
}

bool csvfield_digits(const char *s, size_t len)
{
    if (len == 0)
        return false;
    for (size_t i = 0; i < len; i++)
        if (!is_digit(s[i]))
            return false;
    return true;
}

bool csvfield_decimal_comma(const char *s, size_t len, char *out)
{
    size_t i = (len > 0 && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
    const char *comma = memchr(s, ',', len);

    if (!comma)
        return false;
    size_t c = (size_t)(comma - s);
    if (c == i || !csvfield_digits(s + i, c - i) || !csvfield_digits(comma + 1, len - c - 1))
        return false;
    memcpy(out, s, len);
    out[c] = '.';
    out[len] = '\0';
    return true;
}

void csvfield_name_add(char *list, size_t size, unsigned k, const char *s, size_t len)
{
    size_t o = strlen(list);
    char q[NAME_QUOTE + 4];
    size_t n = 0;

    if (size < 8 || (o >= 3 && !strcmp(list + o - 3, "...")))
        return;
    for (size_t i = 0; i < len && i < NAME_QUOTE; i++)
        q[n++] = s[i] >= 0x20 && s[i] < 0x7f && s[i] != '\'' ? s[i] : '?';
    if (len > NAME_QUOTE) {
        memcpy(q + n, "...", 3);
        n += 3;
    }
    q[n] = '\0';
    int w = snprintf(list + o, size - o, "%s%u '%s'", o ? ", " : "", k, q);
    if (w < 0 || (size_t)w >= size - o) /* full: end it with "..." */
        strcpy(list + (o + 4 < size ? o : size - 4), "...");
}

/* 10^0 .. 10^22: every one exact in binary64. */
static const double pow10_exact[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                     1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                     1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

#define FAST_DIGITS  19                  /* significant digits an uint64_t always holds */
#define FAST_MANT    (UINT64_C(1) << 53) /* every integer up to it is a double */
#define FAST_EXP_MAX 22                  /* 10^22 is the largest exact power of ten */

/* The digits of @s from *@i on into *@m (leading zeros not counted in *@nd); the count. */
static inline size_t scan_digits(const char *s, size_t len, size_t *i, uint64_t *m, int *nd)
{
    size_t j = *i, start = *i;
    uint64_t acc = *m;
    int d = *nd;

    for (; j < len && is_digit(s[j]); j++) {
        if (acc == 0 && s[j] == '0') /* a leading zero: no significant digit */
            continue;
        if (++d <= FAST_DIGITS)
            acc = acc * 10u + (uint64_t)(s[j] - '0');
    }
    *i = j;
    *m = acc;
    *nd = d;
    return j - start;
}

/* An exponent e/E[sign]digits from *@i on into *@e: false when it is malformed. */
static bool scan_exponent(const char *s, size_t len, size_t *i, int *e)
{
    bool neg = false;
    int x = 0;

    if (*i == len || (s[*i] != 'e' && s[*i] != 'E'))
        return true;
    (*i)++;
    if (*i < len && (s[*i] == '+' || s[*i] == '-'))
        neg = s[(*i)++] == '-';
    if (*i == len || !is_digit(s[*i]))
        return false;
    for (; *i < len && is_digit(s[*i]); (*i)++)
        if (x < 1000)
            x = x * 10 + (s[*i] - '0');
    *e = neg ? -x : x;
    return true;
}

bool csvfield_number(const char *s, size_t len, bool comma, double *v)
{
#if !defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD != 0
    return false; /* extended intermediates could round twice: strtod() decides */
#endif
    size_t i = 0, ni, nf = 0;
    uint64_t m = 0;
    int nd = 0, e = 0;
    bool neg = false, dcomma = false;

    if (i < len && (s[i] == '+' || s[i] == '-'))
        neg = s[i++] == '-';
    ni = scan_digits(s, len, &i, &m, &nd);
    if (i < len && (s[i] == '.' || (comma && s[i] == ','))) {
        dcomma = s[i++] == ',';
        nf = scan_digits(s, len, &i, &m, &nd); /* every fraction digit scales */
    }
    if (ni + nf == 0 || (dcomma && (ni == 0 || nf == 0)))
        return false; /* no digit; a decimal comma needs digits on both sides */
    if (!dcomma && !scan_exponent(s, len, &i, &e))
        return false;
    e -= (int)nf;
    if (i != len || nd > FAST_DIGITS || m > FAST_MANT || e < -FAST_EXP_MAX || e > FAST_EXP_MAX)
        return false;
    double d = (double)m;
    d = e >= 0 ? d * pow10_exact[e] : d / pow10_exact[-e];
    *v = neg ? -d : d;
    return true;
}
