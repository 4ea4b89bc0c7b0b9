/*
 * scene.c - read a scene INI file (see scene.h): the line reader, the sections, the
 * messages and the public entry points. The keys are in scene_keys.c (one table row per
 * key), the checks after the last line in scene_check.c; scene_int.h is their interface.
 *
 * inih does the INI syntax. Both scene_load() and scene_parse() feed it from memory
 * through one line reader of ours (ini_parse_stream), which
 *   - counts lines, so that every message names the line it is about;
 *   - strips leading blanks, so that inih's multi-line continuation (an indented line
 *     continues the previous value) never applies: indented keys are plain keys;
 *   - opens each section at its header line, so that empty, duplicated and unknown
 *     sections are seen (inih reports only keys, and merges repeated sections);
 *   - rejects lines that are neither blank, comment, "[section]" nor "key = value".
 * The inih handler then checks one key against the key table of the current section.
 * Cross-key checks (rate/smpl_prd, sample count, temperature ramps, CAN ids) run after
 * the last line. All state lives in one struct parse_state, which is both inih's stream
 * and user pointer.
 */
#include "core/scene.h"

#include "core/adis_limits.h"
#include "core/frame.h"
#include "core/infile.h"
#include "core/j1939.h"
#include "core/scene_int.h"

#include <ini.h>

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SCENE_FILE_MAX          (1024L * 1024L) /* scene_load() rejects larger files */
#define DEFAULT_SEED            1u
#define DEFAULT_TEMP_C          25.0
#define J1939_DEFAULT_SA        0x80u
#define DEFAULT_BITRATE         500e3
#define DEFAULT_FD_DATA_BITRATE 2e6
#define KEY_LIST_MAX            512 /* the "known:" list of a section's keys */

/* ---- messages ---------------------------------------------------------------------- */

/* @s with every byte outside printable ASCII written as \xNN (a message never echoes raw
 * control or non-UTF-8 bytes of a hostile file), truncated to fit @size. */
static void escape_text(char *out, size_t size, const char *s)
{
    size_t o = 0;

    for (; *s && o + 1 < size; s++) {
        unsigned char c = (unsigned char)*s;
        if (c >= 0x20 && c < 0x7f)
            out[o++] = (char)c;
        else if (o + 5 < size)
            o += (size_t)snprintf(out + o, size - o, "\\x%02x", c);
        else
            break;
    }
    out[o] = '\0';
}

/* Record the first error: "ORIGIN:LINE: text" (line > 0) or "ORIGIN: text", escaped. */
static int vfail_at(struct parse_state *st, int line, const char *fmt, va_list ap)
    __attribute__((format(printf, 3, 0)));
static int vfail_at(struct parse_state *st, int line, const char *fmt, va_list ap)
{
    char raw[SCENE_ERR_MAX];
    int n;

    if (st->failed)
        return -EINVAL;
    if (line > 0)
        n = snprintf(raw, sizeof raw, "%s:%d: ", st->origin, line);
    else
        n = snprintf(raw, sizeof raw, "%s: ", st->origin);
    if (n >= 0 && (size_t)n < sizeof raw)
        vsnprintf(raw + n, sizeof raw - (size_t)n, fmt, ap);
    escape_text(st->msg, sizeof st->msg, raw);
    st->failed = 1;
    st->err_line = line;
    return -EINVAL;
}

int scene_fail_at(struct parse_state *st, int line, const char *fmt, ...)
{
    va_list ap;
    int rc;

    va_start(ap, fmt);
    rc = vfail_at(st, line, fmt, ap);
    va_end(ap);
    return rc;
}

int scene_fail(struct parse_state *st, const char *fmt, ...)
{
    va_list ap;
    int rc;

    va_start(ap, fmt);
    rc = vfail_at(st, st->lineno, fmt, ap);
    va_end(ap);
    return rc;
}

static void copy_err(char *err, size_t errsz, const char *msg)
{
    size_t n;

    if (!err || errsz == 0)
        return;
    n = strnlen(msg, errsz - 1);
    memcpy(err, msg, n);
    err[n] = '\0';
}

/* ---- sections ---------------------------------------------------------------------- */

static int open_scene(struct parse_state *st)
{
    if (st->scene_line)
        return scene_fail(st, "duplicated section [scene] (first at line %d)", st->scene_line);
    st->scene_line = st->lineno;
    st->sect = SECT_SCENE;
    st->g = NULL;
    st->key_line = st->scene_key_line;
    return 0;
}

static void gyro_defaults(struct scene_gyro *g, size_t index, int line)
{
    memset(g, 0, sizeof *g);
    g->can_id = FRAME_DEFAULT_BASE_ID + (uint32_t)index;
    g->range_code = FRAME_RANGE_320;
    g->lsb_dps = frame_range_lsb(FRAME_RANGE_320);
    g->sat_counts = ADIS_SAT_DEFAULT;
    g->temp_c = DEFAULT_TEMP_C;
    g->gyro_scale = ADIS_GYRO_SCALE_ONE;
    g->j1939_sa = J1939_DEFAULT_SA;
    g->j1939_priority = J1939_ARI_PRIORITY;
    g->supply_v = FRAME_SUPPLY_NOMINAL_V;
    g->batch = SCENE_DEFAULT_BATCH;
    g->line = line;
}

static int open_gyro(struct parse_state *st, const char *name, size_t len)
{
    struct scene *sc = st->sc;

    if (!scene_valid_name(name, len))
        return scene_fail(st, "[gyro %.*s]: a gyro name is 1..%d characters of A-Z a-z 0-9 _ . -",
                          (int)len, name, SCENE_NAME_MAX - 1);
    for (size_t i = 0; i < sc->ngyros; i++)
        if (strlen(sc->gyro[i].name) == len && memcmp(sc->gyro[i].name, name, len) == 0)
            return scene_fail(st, "duplicated section [gyro %.*s] (first at line %d)", (int)len,
                              name, sc->gyro[i].line);
    if (sc->ngyros == SCENE_MAX_GYROS)
        return scene_fail(st, "[gyro %.*s]: too many gyros (at most %d)", (int)len, name,
                          SCENE_MAX_GYROS);
    st->g = &sc->gyro[sc->ngyros];
    gyro_defaults(st->g, sc->ngyros, st->lineno);
    memcpy(st->g->name, name, len);
    st->g->name[len] = '\0';
    st->key_line = st->gyro_key_line[sc->ngyros];
    sc->ngyros++;
    st->sect = SECT_GYRO;
    return 0;
}

static void trim(const char **s, size_t *len)
{
    while (*len > 0 && (**s == ' ' || **s == '\t')) {
        (*s)++;
        (*len)--;
    }
    while (*len > 0 && ((*s)[*len - 1] == ' ' || (*s)[*len - 1] == '\t'))
        (*len)--;
}

/* A "[...]" line of @len bytes (trailing blanks already cut). */
static int open_section(struct parse_state *st, const char *line, size_t len)
{
    const char *close = memchr(line, ']', len);
    const char *text = line + 1;
    const char *after;
    size_t tlen;

    if (!close)
        return scene_fail(st, "'%.40s': section header without ']'", line);
    after = close + 1 + strspn(close + 1, " \t");
    if (after < line + len && *after != ';' && *after != '#')
        return scene_fail(st, "'%.40s': unexpected text after ']'", line);
    tlen = (size_t)(close - text);
    if (tlen > SCENE_SECTION_TEXT_MAX)
        return scene_fail(st, "'%.40s...': section name too long", line);
    memcpy(st->sect_text, text, tlen);
    st->sect_text[tlen] = '\0';
    trim(&text, &tlen);
    if (tlen == 5 && memcmp(text, "scene", 5) == 0)
        return open_scene(st);
    if (tlen > 5 && memcmp(text, "gyro", 4) == 0 && (text[4] == ' ' || text[4] == '\t')) {
        const char *name = text + 4;
        size_t nlen = tlen - 4;
        trim(&name, &nlen);
        return open_gyro(st, name, nlen);
    }
    return scene_fail(st, "unknown section [%.*s] (want [scene] or [gyro NAME])", (int)tlen, text);
}

/* ---- the reader and the inih handler ----------------------------------------------- */

/* Blank, comment, "[section]" or "key = value"; opens sections. */
static int check_line(struct parse_state *st, const char *line)
{
    size_t len = strlen(line);

    while (len > 0 && (line[len - 1] == ' ' || line[len - 1] == '\t' || line[len - 1] == '\r' ||
                       line[len - 1] == '\n'))
        len--;
    if (len == 0 || line[0] == ';' || line[0] == '#')
        return 0;
    if (line[0] == '[')
        return open_section(st, line, len);
    if (strcspn(line, "=:") >= len)
        return scene_fail(st, "'%.*s': expected 'key = value' or '[section]'",
                          len > 40 ? 40 : (int)len, line);
    return 0;
}

/* inih's fgets-style reader over st->pos: one whole line per call, leading blanks cut. */
static char *read_line(char *str, int num, void *stream)
{
    struct parse_state *st = stream;
    const char *p = st->pos;
    const char *nl;
    size_t len;

    if (st->failed || *p == '\0')
        return NULL;
    nl = strchr(p, '\n');
    len = nl ? (size_t)(nl - p) + 1 : strlen(p);
    st->pos = p + len;
    st->lineno++;
    if (st->lineno == 1 && strncmp(p, "\xef\xbb\xbf", 3) == 0) {
        p += 3;
        len -= 3;
    }
    for (; len > 0 && (*p == ' ' || *p == '\t'); len--)
        p++;
    if (num < 3 || len >= (size_t)num) {
        scene_fail(st, "line too long (at most %d characters)", num - 2);
        return NULL;
    }
    memcpy(str, p, len);
    str[len] = '\0';
    return check_line(st, str) ? NULL : str;
}

static int handle_key(void *user, const char *section, const char *name, const char *value)
{
    struct parse_state *st = user;
    char list[KEY_LIST_MAX];
    int i;

    if (st->failed)
        return 0;
    if (st->sect == SECT_NONE)
        return !scene_fail(st, "key '%s' outside any section (write [scene] or [gyro NAME] first)",
                           name);
    if (strcmp(section, st->sect_text) != 0)
        return !scene_fail(st, "key '%s': section header [%s] not understood", name, section);
    i = scene_key_index(st, name);
    if (i < 0)
        return !scene_fail(st, "unknown key '%s' in [%s] (known: %s)", name, st->sect_text,
                           scene_key_list(st, list, sizeof list));
    if (st->key_line[i])
        return !scene_fail(st, "%s: duplicated key (first at line %d)", name, st->key_line[i]);
    st->key_line[i] = st->lineno;
    return scene_key_set(st, i, value) == 0;
}

size_t scene_ari_messages(const struct scene *sc, struct scene_ari *msg)
{
    size_t n = 0;

    for (size_t i = 0; sc && msg && i < sc->ngyros; i++) {
        const struct scene_gyro *g = &sc->gyro[i];
        size_t k = 0;
        if (g->format != SCENE_FMT_J1939)
            continue;
        while (k < n && msg[k].sa != g->j1939_sa)
            k++;
        if (k == n) {
            msg[n] = (struct scene_ari){
                .sa = g->j1939_sa, .priority = g->j1939_priority, .gyro = {-1, -1, -1}};
            n++;
        }
        msg[k].gyro[g->j1939_axis] = (int)i;
    }
    return n;
}

/* ---- entry points ------------------------------------------------------------------ */

/* Default scene name: @origin's base name without ".ini". */
static void default_name(char *name, const char *origin)
{
    const char *base = strrchr(origin, '/');
    size_t len;

    base = base ? base + 1 : origin;
    len = strlen(base);
    if (len > 4 && strcmp(base + len - 4, ".ini") == 0)
        len -= 4;
    if (len >= SCENE_NAME_MAX)
        len = SCENE_NAME_MAX - 1;
    memcpy(name, base, len);
    name[len] = '\0';
}

static void state_init(struct parse_state *st, struct scene *sc, const char *text,
                       const char *origin)
{
    memset(st, 0, sizeof *st);
    st->sc = sc;
    st->origin = origin;
    st->pos = text;
    memset(sc, 0, sizeof *sc);
    default_name(sc->name, origin);
    sc->seed = DEFAULT_SEED;
    sc->end_id = FRAME_DEFAULT_END_ID;
    sc->bitrate_bps = DEFAULT_BITRATE;
    sc->fd_data_bitrate_bps = DEFAULT_FD_DATA_BITRATE;
}

int scene_parse(const char *text, const char *origin, struct scene *sc, char *err, size_t errsz)
{
    struct parse_state st;
    int ret;

    if (!origin)
        origin = "scene";
    if (!text || !sc) {
        copy_err(err, errsz, "scene_parse: no text or no scene");
        return -EINVAL;
    }
    state_init(&st, sc, text, origin);
    ret = ini_parse_stream(read_line, &st, handle_key, &st);
    if (ret == -2) {
        copy_err(err, errsz, "out of memory");
        return -ENOMEM;
    }
    if (ret > 0 && (!st.failed || ret < st.err_line)) {
        st.failed = 0;
        scene_fail_at(&st, ret, "syntax error: expected 'key = value' or '[section]'");
    }
    if (!st.failed)
        (void)scene_check(&st);
    if (st.failed) {
        copy_err(err, errsz, st.msg);
        return -EINVAL;
    }
    copy_err(err, errsz, "");
    return 0;
}

/* Read at most SCENE_FILE_MAX bytes of @path into a NUL-terminated malloc'ed buffer. */
static int read_file(const char *path, char **out, char *err, size_t errsz)
{
    FILE *f;
    char *buf;
    size_t n;
    int rc = infile_open(path, &f); /* a regular file: never a FIFO's blocking open */

    if (rc) {
        snprintf(err, errsz, "%s: cannot open: %s", path, infile_strerror(path, rc));
        return rc;
    }
    buf = malloc((size_t)SCENE_FILE_MAX + 2);
    if (!buf) {
        fclose(f);
        snprintf(err, errsz, "%s: out of memory", path);
        return -ENOMEM;
    }
    errno = 0;
    n = fread(buf, 1, (size_t)SCENE_FILE_MAX + 1, f);
    if (ferror(f)) {
        rc = errno ? -errno : -EIO;
        snprintf(err, errsz, "%s: cannot read: %s", path, strerror(-rc));
    } else if (n > (size_t)SCENE_FILE_MAX) {
        rc = -EFBIG;
        snprintf(err, errsz, "%s: larger than %ld bytes; not a scene", path, SCENE_FILE_MAX);
    }
    fclose(f);
    if (rc) {
        free(buf);
        return rc;
    }
    buf[n] = '\0';
    *out = buf;
    return (int)n;
}

/* Where the scene came from, and the directory relative paths in it refer to. */
static void scene_set_origin(struct scene *sc, const char *path)
{
    const char *slash = strrchr(path, '/');
    snprintf(sc->origin, sizeof sc->origin, "%s", path);
    if (!slash)
        snprintf(sc->base_dir, sizeof sc->base_dir, ".");
    else if (slash == path)
        snprintf(sc->base_dir, sizeof sc->base_dir, "/");
    else
        snprintf(sc->base_dir, sizeof sc->base_dir, "%.*s", (int)(slash - path), path);
}

int scene_load(const char *path, struct scene *sc, char *err, size_t errsz)
{
    char msg[SCENE_ERR_MAX];
    char *buf = NULL;
    const char *nul;
    int n, rc;

    if (!path) {
        copy_err(err, errsz, "scene_load: no path");
        return -EINVAL;
    }
    n = read_file(path, &buf, msg, sizeof msg);
    if (n < 0) {
        copy_err(err, errsz, msg);
        return n;
    }
    nul = memchr(buf, '\0', (size_t)n);
    if (nul) {
        int line = 1;
        for (const char *p = buf; p < nul; p++)
            line += *p == '\n';
        snprintf(msg, sizeof msg, "%s:%d: %s", path, line, infile_nul_why(buf, (size_t)n));
        copy_err(err, errsz, msg);
        free(buf);
        return -EINVAL;
    }
    rc = scene_parse(buf, path, sc, err, errsz);
    free(buf);
    if (rc == 0)
        scene_set_origin(sc, path);
    return rc;
}

bool scene_decimates(const struct scene *sc)
{
    return sc->read_rate_hz > 0.0 && sc->read_rate_hz < sc->rate_hz;
}

double scene_record_tau0(const struct scene *sc)
{
    return scene_decimates(sc) ? sc->read_tau_s : sc->tau0_s;
}

uint64_t scene_record_len(const struct scene *sc)
{
    return scene_decimates(sc) ? sc->reads : sc->samples;
}

uint32_t scene_gyro_id(const struct scene_gyro *g)
{
    if (g->format == SCENE_FMT_J1939)
        return FRAME_ID_EXT | j1939_id(g->j1939_priority, J1939_PGN_ARI, g->j1939_sa);
    return g->extended ? FRAME_ID_EXT | g->can_id : g->can_id;
}

uint64_t scene_housekeeping_period(const struct scene *sc, const struct scene_gyro *g)
{
    double read_hz = sc->read_rate_hz > 0.0 ? sc->read_rate_hz : sc->rate_hz;
    double p;

    if (!g->has_housekeeping || !(g->housekeeping_hz > 0.0))
        return 0;
    p = floor(read_hz / g->housekeeping_hz + 0.5);
    return p < 1.0 ? 1 : (uint64_t)p;
}

uint32_t scene_gyro_housekeeping_id(const struct scene_gyro *g)
{
    uint32_t id = g->housekeeping_id ? g->housekeeping_id : g->can_id + SCENE_HOUSEKEEPING_OFFSET;

    return g->extended ? FRAME_ID_EXT | id : id;
}

const struct scene_gyro *scene_find_gyro(const struct scene *sc, uint32_t can_id)
{
    for (size_t i = 0; sc && i < sc->ngyros; i++)
        if (sc->gyro[i].format != SCENE_FMT_J1939 && scene_gyro_id(&sc->gyro[i]) == can_id)
            return &sc->gyro[i];
    return NULL;
}

const struct scene_gyro *scene_find_gyro_name(const struct scene *sc, const char *name)
{
    for (size_t i = 0; sc && name && i < sc->ngyros; i++)
        if (strcmp(sc->gyro[i].name, name) == 0)
            return &sc->gyro[i];
    return NULL;
}
