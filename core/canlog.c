/*
 * canlog.c - can-utils "candump -L" log lines, formatted and parsed (see canlog.h).
 *
 * The compact frame syntax follows the conventions documented for can-utils lib.c
 * (sprint_canframe/parse_canframe) and candump/canplayer: 3 or 8 hex-digit ids, '#',
 * hex data with optional '.' separators, "R[len]" remote frames, "##<flags>" CAN FD,
 * "_<raw dlc>" for 8-byte classic frames, CAN_ERR_FLAG in the id of error frames.
 * This is an independent implementation (no can-utils code). The parser is a single
 * forward scan over the NUL-terminated line: it never looks past the NUL (every
 * look-ahead first checks the previous character) and never allocates.
 */
#include "core/canlog.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#define CANLOG_ERR_FLAG  0x20000000u /* CAN_ERR_FLAG */
#define CANLOG_FLAG_BITS 0xC0000000u /* CAN_EFF_FLAG | CAN_RTR_FLAG: never in a log id */
#define CANLOG_EFF_MASK  0x1FFFFFFFu
#define CANLOG_SFF_MASK  0x7FFu
#define CANLOG_FD_MASK   0x03u /* CANFD_BRS | CANFD_ESI */
#define CANLOG_CC_MAX    8u

static const char canlog_hex[] = "0123456789ABCDEF";

/* Parser state: the read position and, on failure, what was wrong. */
struct cursor {
    const char *p;
    const char *why;
};

static int fail(struct cursor *c, const char *why)
{
    c->why = why;
    return -EINVAL;
}

static int hexval(char ch)
{
    if (ch >= '0' && ch <= '9')
        return ch - '0';
    if (ch >= 'A' && ch <= 'F')
        return ch - 'A' + 10;
    if (ch >= 'a' && ch <= 'f')
        return ch - 'a' + 10;
    return -1;
}

static bool is_blank(char ch)
{
    return ch == ' ' || ch == '\t';
}

static bool is_data_end(char ch)
{
    return ch == '\0' || is_blank(ch) || ch == '\r' || ch == '\n' || ch == '_';
}

static bool fd_len_valid(unsigned len)
{
    return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 ||
           len == 64;
}

static const char *skip_blanks(const char *p)
{
    while (is_blank(*p))
        p++;
    return p;
}

/* Optional "\r", optional "\n". */
static const char *skip_eol(const char *p)
{
    if (*p == '\r')
        p++;
    if (*p == '\n')
        p++;
    return p;
}

/* ---- formatting ---- */

static bool iface_valid(const char *iface)
{
    size_t n = strnlen(iface, CANLOG_IFNAME_MAX);

    if (n == 0 || n >= CANLOG_IFNAME_MAX)
        return false;
    for (size_t i = 0; i < n; i++) {
        unsigned char ch = (unsigned char)iface[i];
        if (ch <= ' ' || ch == 0x7F)
            return false;
    }
    return true;
}

static bool raw_dlc_valid(const struct canlog_frame *f)
{
    return f->raw_dlc == 0 || (f->len == CANLOG_CC_MAX && f->raw_dlc >= 9 && f->raw_dlc <= 15);
}

static int check_frame(const struct canlog_frame *f)
{
    uint32_t id_max = (f->extended || f->kind == CANLOG_ERROR) ? CANLOG_EFF_MASK : CANLOG_SFF_MASK;

    if (!iface_valid(f->iface) || f->nsec >= 1000000000u || f->can_id > id_max)
        return -EINVAL;
    switch (f->kind) {
    case CANLOG_DATA:
    case CANLOG_REMOTE:
        return f->len <= CANLOG_CC_MAX && raw_dlc_valid(f) ? 0 : -EINVAL;
    case CANLOG_FD:
        return fd_len_valid(f->len) ? 0 : -EINVAL;
    case CANLOG_ERROR:
        return f->len <= CANLOG_CC_MAX ? 0 : -EINVAL;
    default:
        return -EINVAL;
    }
}

static char *put_hex(char *s, uint32_t v, unsigned digits)
{
    for (unsigned i = digits; i > 0; i--) {
        s[i - 1] = canlog_hex[v & 0xFu];
        v >>= 4;
    }
    return s + digits;
}

static char *put_data(char *s, const uint8_t *data, unsigned len)
{
    for (unsigned i = 0; i < len; i++)
        s = put_hex(s, data[i], 2);
    return s;
}

/* The compact frame ("250#55BF..."); @f has passed check_frame(). */
static char *format_frame(char *s, const struct canlog_frame *f)
{
    if (f->kind == CANLOG_ERROR)
        s = put_hex(s, f->can_id | CANLOG_ERR_FLAG, 8);
    else
        s = put_hex(s, f->can_id, f->extended ? 8 : 3);
    *s++ = '#';
    switch (f->kind) {
    case CANLOG_REMOTE:
        *s++ = 'R';
        if (f->len)
            *s++ = (char)('0' + f->len);
        break;
    case CANLOG_FD:
        *s++ = '#';
        s = put_hex(s, f->fd_flags & CANLOG_FD_MASK, 1);
        s = put_data(s, f->data, f->len);
        break;
    case CANLOG_DATA:
    case CANLOG_ERROR:
    default:
        s = put_data(s, f->data, f->len);
        break;
    }
    if (f->raw_dlc && (f->kind == CANLOG_DATA || f->kind == CANLOG_REMOTE)) {
        *s++ = '_';
        s = put_hex(s, f->raw_dlc, 1);
    }
    return s;
}

int canlog_format(const struct canlog_frame *f, char *buf, size_t size)
{
    char tmp[CANLOG_LINE_MAX];
    char *s;
    size_t len;
    int n;

    if (!f || !buf || check_frame(f))
        return -EINVAL;
    n = snprintf(tmp, sizeof tmp, "(%010llu.%06u) %s ", (unsigned long long)f->sec,
                 (unsigned)(f->nsec / 1000u), f->iface);
    if (n < 0 || (size_t)n >= sizeof tmp)
        return -EINVAL;
    s = format_frame(tmp + n, f);
    *s++ = '\n';
    len = (size_t)(s - tmp);
    if (len + 1 > size) {
        if (size)
            buf[0] = '\0';
        return -ENOSPC;
    }
    memcpy(buf, tmp, len);
    buf[len] = '\0';
    return (int)len;
}

/* ---- parsing ---- */

static bool is_skip_line(const char *p)
{
    p = skip_blanks(p);
    if (*p == '#' || strncmp(p, "DROPCOUNT", 9) == 0)
        return true;
    return *skip_eol(p) == '\0';
}

/* Decimal digits into @v; @ndig gets their count. Return -1 on overflow. */
static int scan_dec(const char **pp, uint64_t *v, unsigned *ndig)
{
    const char *p = *pp;
    uint64_t x = 0;
    unsigned n = 0;
    int rc = 0;

    for (; *p >= '0' && *p <= '9'; p++, n++) {
        unsigned d = (unsigned)(*p - '0');
        if (x > (UINT64_MAX - d) / 10u)
            rc = -1;
        else
            x = x * 10u + d;
    }
    *pp = p;
    *v = x;
    *ndig = n;
    return rc;
}

static int parse_timestamp(struct cursor *c, struct canlog_frame *f)
{
    uint64_t sec, frac;
    unsigned nd;

    if (*c->p != '(')
        return fail(c, "missing timestamp '('");
    c->p++;
    if (scan_dec(&c->p, &sec, &nd) || nd == 0)
        return fail(c, "bad timestamp seconds");
    if (*c->p != '.')
        return fail(c, "missing '.' in timestamp");
    c->p++;
    if (scan_dec(&c->p, &frac, &nd) || (nd != 6 && nd != 9))
        return fail(c, "timestamp needs 6 or 9 fractional digits");
    if (*c->p != ')')
        return fail(c, "missing ')' after timestamp");
    c->p++;
    f->sec = sec;
    f->nsec = (uint32_t)(nd == 6 ? frac * 1000u : frac);
    return 0;
}

static int parse_iface(struct cursor *c, struct canlog_frame *f)
{
    size_t n = 0;

    if (!is_blank(*c->p))
        return fail(c, "missing blank after timestamp");
    c->p = skip_blanks(c->p);
    while (c->p[n] && !is_blank(c->p[n]) && c->p[n] != '\r' && c->p[n] != '\n') {
        if (n == CANLOG_IFNAME_MAX - 1)
            return fail(c, "interface name longer than 15 characters");
        n++;
    }
    if (n == 0)
        return fail(c, "missing interface name");
    for (size_t i = 0; i < n; i++)
        if ((unsigned char)c->p[i] < ' ' || c->p[i] == 0x7F)
            return fail(c, "control character in interface name");
    memcpy(f->iface, c->p, n);
    f->iface[n] = '\0';
    c->p += n;
    if (!is_blank(*c->p))
        return fail(c, "missing frame after interface name");
    c->p = skip_blanks(c->p);
    if (*skip_eol(c->p) == '\0')
        return fail(c, "missing frame after interface name");
    return 0;
}

/* Range checks and flags of an id of @ext (8-digit) form. */
static int classify_id(struct cursor *c, struct canlog_frame *f, uint32_t id, bool ext)
{
    if (!ext) {
        if (id > CANLOG_SFF_MASK)
            return fail(c, "11-bit CAN id above 0x7FF");
        f->can_id = id;
        return 0;
    }
    f->extended = true;
    if ((id & CANLOG_FLAG_BITS) && (id & CANLOG_ERR_FLAG))
        return fail(c, "error frame id with EFF/RTR flag bits set");
    if (id & CANLOG_FLAG_BITS)
        return fail(c, "29-bit CAN id above 0x1FFFFFFF");
    if (id & CANLOG_ERR_FLAG)
        f->kind = CANLOG_ERROR;
    f->can_id = id & CANLOG_EFF_MASK;
    return 0;
}

static int parse_id(struct cursor *c, struct canlog_frame *f)
{
    uint32_t id = 0;
    unsigned n = 0;
    int v;

    while ((v = hexval(c->p[n])) >= 0) {
        if (n == 8)
            return fail(c, "CAN id longer than 8 hex digits");
        id = (id << 4) | (uint32_t)v;
        n++;
    }
    if (c->p[n] != '#')
        return fail(c, is_data_end(c->p[n]) ? "missing '#' after CAN id" : "invalid hex in CAN id");
    if (n != 3 && n != 8)
        return fail(c, "CAN id must be 3 or 8 hex digits");
    c->p += n + 1;
    return classify_id(c, f, id, n == 8);
}

static int parse_byte(struct cursor *c, uint8_t *b)
{
    int hi = hexval(c->p[0]);
    int lo;

    if (hi < 0)
        return fail(c, "invalid hex in data");
    lo = hexval(c->p[1]);
    if (lo < 0)
        return fail(c, is_data_end(c->p[1]) || c->p[1] == '.' ? "odd number of hex digits in data"
                                                              : "invalid hex in data");
    *b = (uint8_t)((hi << 4) | lo);
    c->p += 2;
    return 0;
}

/* Hex bytes, each optionally preceded by one '.', up to @max of them. */
static int parse_data(struct cursor *c, struct canlog_frame *f, unsigned max)
{
    unsigned n = 0;
    uint8_t b;

    for (;;) {
        bool dot = *c->p == '.';
        if (dot)
            c->p++;
        if (is_data_end(*c->p) && !dot)
            break;
        if (is_data_end(*c->p))
            return fail(c, "'.' not followed by a data byte");
        if (parse_byte(c, &b))
            return -EINVAL;
        if (n == max)
            return fail(c, max == CANLOG_CC_MAX ? "more than 8 data bytes in a classic frame"
                                                : "more than 64 data bytes in a CAN FD frame");
        f->data[n++] = b;
    }
    f->len = (uint8_t)n;
    return 0;
}

/* "_X" after an 8-byte classic frame: the raw DLC 9..F. */
static int parse_raw_dlc(struct cursor *c, struct canlog_frame *f)
{
    int v;

    if (f->len != CANLOG_CC_MAX)
        return fail(c, "raw DLC suffix on a frame that is not 8 bytes long");
    v = hexval(c->p[1]);
    if (v < 9)
        return fail(c, "raw DLC suffix must be 9..F");
    f->raw_dlc = (uint8_t)v;
    c->p += 2;
    return 0;
}

static int parse_remote(struct cursor *c, struct canlog_frame *f)
{
    c->p++; /* 'R' */
    f->kind = CANLOG_REMOTE;
    if (*c->p >= '0' && *c->p <= '9') {
        if (*c->p > '8')
            return fail(c, "remote frame length above 8");
        f->len = (uint8_t)(*c->p - '0');
        c->p++;
    }
    if (*c->p == '_')
        return parse_raw_dlc(c, f);
    return 0;
}

static int parse_fd(struct cursor *c, struct canlog_frame *f)
{
    int flags = hexval(c->p[1]);

    f->kind = CANLOG_FD;
    if (flags < 0)
        return fail(c, "missing CAN FD flags nibble after '##'");
    f->fd_flags = (uint8_t)((unsigned)flags & CANLOG_FD_MASK);
    c->p += 2;
    if (parse_data(c, f, CANLOG_DATA_MAX))
        return -EINVAL;
    if (!fd_len_valid(f->len))
        return fail(c, "CAN FD length is not 0..8, 12, 16, 20, 24, 32, 48 or 64");
    return 0;
}

static int parse_frame(struct cursor *c, struct canlog_frame *f)
{
    bool remote, fd;

    if (parse_id(c, f))
        return -EINVAL;
    remote = *c->p == 'R' || *c->p == 'r';
    fd = *c->p == '#';
    if (f->kind == CANLOG_ERROR && (remote || fd))
        return fail(c, "error frame must be a classic data frame");
    if (remote)
        return parse_remote(c, f);
    if (fd)
        return parse_fd(c, f);
    if (parse_data(c, f, CANLOG_CC_MAX))
        return -EINVAL;
    if (*c->p == '_' && f->kind == CANLOG_ERROR)
        return fail(c, "raw DLC suffix on an error frame");
    if (*c->p == '_')
        return parse_raw_dlc(c, f);
    return 0;
}

/* Optional " T" / " R" (candump -x direction), optional line end, then NUL. */
static int parse_tail(struct cursor *c)
{
    const char *p = c->p;

    if (p[0] == ' ' && (p[1] == 'T' || p[1] == 'R'))
        p += 2;
    p = skip_eol(p);
    if (*p != '\0')
        return fail(c, "unexpected characters after the frame");
    return 0;
}

int canlog_parse(const char *line, struct canlog_frame *f, const char **why)
{
    struct cursor c = {line, NULL};
    int rc;

    if (why)
        *why = NULL;
    if (f)
        memset(f, 0, sizeof *f);
    if (!line || !f) {
        if (why)
            *why = "NULL argument";
        return -EINVAL;
    }
    if (is_skip_line(line))
        return 1;
    c.p = skip_blanks(line);
    rc = parse_timestamp(&c, f);
    if (!rc)
        rc = parse_iface(&c, f);
    if (!rc)
        rc = parse_frame(&c, f);
    if (!rc)
        rc = parse_tail(&c);
    if (rc && why)
        *why = c.why;
    return rc;
}
