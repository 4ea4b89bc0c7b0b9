/*
 * csvfield.c - CSV field meanings for the record reader (csvfield.h).
 */
#include "analysis/csvfield.h"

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
