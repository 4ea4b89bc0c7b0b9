/*
 * test_logread.c - candump -L logs into a stream (analysis/logread.c): frames fed with
 * their timestamps, skipped lines counted, CAN FD / error / remote frames counted, a
 * malformed line, a NUL byte and an over-long line each stop the read naming the line
 * while the frames before it stay in the stream, an empty file, and a simulated run
 * written the way gyro-sim writes it (canlog_format) read back sample for sample.
 */
#include "testutil.h"

#include "analysis/avar.h"
#include "core/canlog.h"
#include "core/frame.h"
#include "core/j1939.h"
#include "analysis/logread.h"
#include "core/scene.h"
#include "sim/simrun.h"
#include "analysis/stream.h"

#include <errno.h>
#include <linux/can.h>
#include <gsl/gsl_errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define GX  0x250u
#define GY  0x251u
#define END FRAME_DEFAULT_END_ID

static const uint32_t ids2[] = {GX, GY};

/* A temporary file holding @len bytes of @text, opened for reading. */
struct tmplog {
    char path[64];
    FILE *f;
};

static void tmp_open(struct tmplog *t, const void *text, size_t len)
{
    strcpy(t->path, "/tmp/gb_logread_XXXXXX");
    int fd = mkstemp(t->path);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, text, len), (ssize_t)len);
    assert_int_equal(close(fd), 0);
    t->f = fopen(t->path, "r");
    assert_non_null(t->f);
}

static void tmp_close(struct tmplog *t)
{
    fclose(t->f);
    assert_int_equal(unlink(t->path), 0);
}

/* Read @text (of @len bytes) as log "NAME" into @st. */
static int read_text(const void *text, size_t len, struct stream *st, struct logread_stats *ls,
                     char *err, size_t errsz)
{
    struct tmplog t;

    tmp_open(&t, text, len);
    int r = logread_stream(t.f, "NAME", st, ls, err, errsz);
    tmp_close(&t);
    return r;
}

/* One candump -L line for a valid raw-mirror sample, appended to @buf. */
static void append_sample(char *buf, size_t size, uint32_t id, int counts, uint8_t seq,
                          uint64_t sec, uint32_t usec)
{
    struct frame_raw fr = {
        .gyro_out = frame_gyro_word(counts, true, false),
        .temp_out = frame_temp_word(0, true, false),
        .range_code = FRAME_RANGE_320,
        .seq = seq,
    };
    struct canlog_frame f = {
        .sec = sec, .nsec = usec * 1000u, .kind = CANLOG_DATA, .can_id = id, .len = FRAME_DLC};
    size_t used = strlen(buf);

    strcpy(f.iface, "vcan0");
    assert_int_equal(frame_raw_encode(id, &fr, f.data), 0);
    assert_true(canlog_format(&f, buf + used, size - used) > 0);
}

static void test_logread_frames_fed(void **state)
{
    char text[1024] = "";
    struct stream st;
    struct logread_stats ls;
    char err[256] = "";

    (void)state;
    append_sample(text, sizeof text, GX, 10, 0, 1700000000u, 1);
    append_sample(text, sizeof text, GY, -20, 0, 1700000000u, 2);
    append_sample(text, sizeof text, GX, 11, 1, 1700000000u, 3900);
    append_sample(text, sizeof text, GY, -21, 2, 1700000001u, 999999); /* 1 lost */
    assert_int_equal(stream_init(&st, ids2, 2, END, 1000), 0);
    assert_int_equal(read_text(text, strlen(text), &st, &ls, err, sizeof err), 0);
    assert_int_equal(ls.lines, 4);
    assert_int_equal(ls.frames, 4);
    assert_int_equal(ls.skipped, 0);
    assert_int_equal(ls.fd_frames, 0);
    assert_int_equal(st.g[0].frames, 2);
    assert_int_equal(st.g[0].n, 2);
    assert_int_equal(st.g[0].counts[0], 10);
    assert_int_equal(st.g[0].counts[1], 11);
    assert_int_equal(st.g[0].first_ts.tv_sec, 1700000000);
    assert_int_equal(st.g[0].first_ts.tv_nsec, 1000);
    assert_int_equal(st.g[0].last_ts.tv_nsec, 3900000);
    assert_int_equal(st.g[1].frames, 2);
    assert_int_equal(st.g[1].lost, 1);
    assert_int_equal(st.g[1].n, 3);
    assert_int_equal(st.g[1].counts[0], -20);
    assert_int_equal(st.g[1].counts[1], AVAR_MISSING);
    assert_int_equal(st.g[1].counts[2], -21);
    assert_int_equal(st.g[1].last_ts.tv_sec, 1700000001);
    assert_int_equal(st.g[1].last_ts.tv_nsec, 999999000);
    assert_int_equal(st.foreign + st.error_frames + st.remote_frames, 0);
    stream_free(&st);
}

static void test_logread_skipped_lines(void **state)
{
    char text[2048] = "# candump log\n"
                      "\n"
                      "   \n"
                      "  # indented comment\n";
    struct stream st;
    struct logread_stats ls;
    char err[256] = "";

    (void)state;
    append_sample(text, sizeof text, GX, 1, 0, 1700000000u, 0);
    strcat(text, "DROPCOUNT: received 3 CAN frame(s)\n"
                 "\r\n");
    append_sample(text, sizeof text, GX, 2, 1, 1700000000u, 1);
    strcat(text, "# trailing comment"); /* no final newline */
    assert_int_equal(stream_init(&st, ids2, 2, END, 1000), 0);
    assert_int_equal(read_text(text, strlen(text), &st, &ls, err, sizeof err), 0);
    assert_int_equal(ls.lines, 9);
    assert_int_equal(ls.skipped, 7);
    assert_int_equal(ls.frames, 2);
    assert_int_equal(st.g[0].frames, 2);
    assert_int_equal(st.g[0].n, 2);
    stream_free(&st);
}

static void test_logread_fd_error_remote_counted(void **state)
{
    static const char text[] =
        "(1700000000.000001) vcan0 250##1"
        "55BF2280140007C3\n" /* FD, a gyro's id */
        "(1700000000.000002) vcan0 123##0"
        "00112233445566778899AABB\n"                            /* FD, 12 bytes */
        "(1700000000.000003) vcan0 20000004#0000000000000000\n" /* error frame */
        "(1700000000.000004) vcan0 250#R\n"                     /* remote */
        "(1700000000.000005) vcan0 250#R8\n"                    /* remote, length 8 */
        "(1700000000.000006) vcan0 12345678#0102\n"             /* 29-bit */
        "(1700000000.000007) vcan0 7FF#\n"                      /* unknown 11-bit */
        "(1700000000.000008) vcan0 250#55BF2280140007C3\n";     /* a good frame */
    struct stream st;
    struct logread_stats ls;
    char err[256] = "";

    (void)state;
    assert_int_equal(stream_init(&st, ids2, 2, END, 1000), 0);
    assert_int_equal(read_text(text, strlen(text), &st, &ls, err, sizeof err), 0);
    assert_int_equal(ls.lines, 8);
    assert_int_equal(ls.frames, 8);
    assert_int_equal(ls.fd_frames, 2);
    assert_int_equal(ls.skipped, 0);
    assert_int_equal(st.foreign, 2 + 2);
    assert_int_equal(st.error_frames, 1);
    assert_int_equal(st.remote_frames, 2);
    assert_int_equal(st.g[0].frames, 1);
    assert_int_equal(st.g[0].n, 1);
    assert_int_equal(st.g[0].counts[0], -171);
    assert_int_equal(st.g[0].crc_errors + st.g[0].bad_frames, 0);
    stream_free(&st);
}

static void test_logread_malformed_line_names_it(void **state)
{
    static const char *const bad[] = {
        "(1700000000.000003 vcan0 250#00\n", /* no ')' */
        "1700000000.000003 vcan0 250#00\n",  /* no '(' */
        "(1700000000.000003) vcan0 250#0G\n",
        "(1700000000.000003) vcan0 2500#00\n",
        "(1700000000.000003) vcan0 250#001122334455667788\n",
        "(1700000000.000003) vcan0\n",
        "garbage\n",
    };
    (void)state;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char text[1024] = "# header\n";
        struct stream st;
        struct logread_stats ls;
        char err[256] = "";

        append_sample(text, sizeof text, GX, 5, 0, 1700000000u, 1);
        append_sample(text, sizeof text, GX, 6, 1, 1700000000u, 2);
        strcat(text, bad[i]); /* line 4 */
        append_sample(text, sizeof text, GX, 7, 2, 1700000000u, 4);
        assert_int_equal(stream_init(&st, ids2, 2, END, 1000), 0);
        assert_int_equal(read_text(text, strlen(text), &st, &ls, err, sizeof err), -EINVAL);
        if (strncmp(err, "NAME:4: ", 8) != 0 || strlen(err) <= 8) {
            print_error("line %zu: err '%s'\n", i, err);
            fail();
        }
        assert_int_equal(ls.lines, 4);
        /* what came before the bad line is kept; nothing after it is read */
        assert_int_equal(st.g[0].frames, 2);
        assert_int_equal(st.g[0].n, 2);
        assert_int_equal(st.g[0].counts[1], 6);
        stream_free(&st);
    }
}

/* A writer killed mid-line (or a full disk) leaves a cut last line without '\n': it is
   left out and counted in truncated, the read succeeds; the same cut line followed by
   '\n', or not the last, is still a malformed line. */
static void test_logread_truncated_last_line(void **state)
{
    static const char *const cut[] = {"(1700000000.0000", "(1700000000.000004) vca",
                                      "(1700000000.000004) vcan0 250#800"};
    (void)state;
    for (size_t i = 0; i < sizeof cut / sizeof cut[0]; i++) {
        char text[1024] = "", with_nl[1100];
        struct stream st;
        struct logread_stats ls;
        char err[256] = "";

        append_sample(text, sizeof text, GX, 5, 0, 1700000000u, 1);
        append_sample(text, sizeof text, GX, 6, 1, 1700000000u, 2);
        snprintf(with_nl, sizeof with_nl, "%s%s\n", text, cut[i]);
        strcat(text, cut[i]);
        assert_int_equal(stream_init(&st, ids2, 2, END, 1000), 0);
        assert_int_equal(read_text(text, strlen(text), &st, &ls, err, sizeof err), 0);
        assert_int_equal(ls.truncated, 1);
        assert_int_equal(ls.lines, 3);
        assert_int_equal(ls.frames, 2);
        assert_int_equal(st.g[0].frames, 2);
        stream_free(&st);

        assert_int_equal(stream_init(&st, ids2, 2, END, 1000), 0);
        assert_int_equal(read_text(with_nl, strlen(with_nl), &st, &ls, err, sizeof err), -EINVAL);
        assert_int_equal(strncmp(err, "NAME:3: ", 8), 0);
        assert_int_equal(ls.truncated, 0);
        stream_free(&st);
    }
}

static void test_logread_nul_byte_names_line(void **state)
{
    char text[1024] = "";
    struct stream st;
    struct logread_stats ls;
    char err[256] = "";

    (void)state;
    append_sample(text, sizeof text, GX, 5, 0, 1700000000u, 1);
    size_t n = strlen(text);
    /* line 2: a frame with a NUL byte in the middle */
    static const char l2[] = "(1700000000.000002) vc\0an0 250#00\n";
    memcpy(text + n, l2, sizeof l2 - 1);
    n += sizeof l2 - 1;
    text[n] = '\0';
    append_sample(text + n, sizeof text - n, GX, 6, 1, 1700000000u, 3);
    n += strlen(text + n);
    assert_int_equal(stream_init(&st, ids2, 2, END, 1000), 0);
    assert_int_equal(read_text(text, n, &st, &ls, err, sizeof err), -EINVAL);
    assert_non_null(strstr(err, "NAME:2: "));
    assert_non_null(strstr(err, "NUL"));
    assert_int_equal(st.g[0].frames, 1);
    stream_free(&st);

    /* a NUL alone in a comment line is caught too */
    static const char l3[] = "# a\0b\n";
    assert_int_equal(stream_init(&st, ids2, 2, END, 1000), 0);
    assert_int_equal(read_text(l3, sizeof l3 - 1, &st, &ls, err, sizeof err), -EINVAL);
    assert_non_null(strstr(err, "NAME:1: "));
    stream_free(&st);
}

static void test_logread_long_line_rejected(void **state)
{
    enum { LONG = LOGREAD_LINE_MAX + 100 };
    char *text = malloc(2 * LONG + 256);
    struct stream st;
    struct logread_stats ls;
    char err[256] = "";

    (void)state;
    assert_non_null(text);
    /* a comment well below the limit is fine */
    text[0] = '#';
    memset(text + 1, 'x', LOGREAD_LINE_MAX - 100);
    strcpy(text + LOGREAD_LINE_MAX - 99, "\n");
    assert_int_equal(stream_init(&st, ids2, 2, END, 1000), 0);
    assert_int_equal(read_text(text, strlen(text), &st, &ls, err, sizeof err), 0);
    assert_int_equal(ls.skipped, 1);
    stream_free(&st);

    /* line 1 a frame, line 2 a comment longer than the limit */
    text[0] = '\0';
    append_sample(text, 256, GX, 5, 0, 1700000000u, 1);
    size_t n = strlen(text);
    text[n] = '#';
    memset(text + n + 1, 'y', LONG);
    strcpy(text + n + 1 + LONG, "\n");
    append_sample(text, 2 * LONG + 256, GX, 6, 1, 1700000000u, 2);
    assert_int_equal(stream_init(&st, ids2, 2, END, 1000), 0);
    assert_int_equal(read_text(text, strlen(text), &st, &ls, err, sizeof err), -EINVAL);
    assert_non_null(strstr(err, "NAME:2: "));
    assert_non_null(strstr(err, "longer"));
    assert_int_equal(st.g[0].frames, 1);
    stream_free(&st);
    free(text);
}

/* A stop flag set (a signal): -EINTR before the next line, the lines before kept; a line of
 * exactly LOGREAD_LINE_MAX bytes still reads. */
static void test_logread_stop_flag(void **state)
{
    char text[512] = "";
    struct stream st;
    struct logread_stats ls;
    struct tmplog t;
    char err[256] = "";
    volatile sig_atomic_t stop = 0;

    (void)state;
    append_sample(text, sizeof text, GX, 5, 0, 1700000000u, 1);
    append_sample(text, sizeof text, GX, 6, 1, 1700000000u, 2);
    assert_int_equal(stream_init(&st, ids2, 2, END, 1000), 0);
    tmp_open(&t, text, strlen(text));
    assert_int_equal(logread_stream_until(t.f, "NAME", &st, &ls, &stop, err, sizeof err), 0);
    assert_int_equal(ls.frames, 2);
    tmp_close(&t);
    stream_free(&st);
    stop = SIGTERM;
    assert_int_equal(stream_init(&st, ids2, 2, END, 1000), 0);
    tmp_open(&t, text, strlen(text));
    assert_int_equal(logread_stream_until(t.f, "NAME", &st, &ls, &stop, err, sizeof err), -EINTR);
    assert_int_equal(ls.lines, 0);
    assert_int_equal(st.g[0].frames, 0);
    tmp_close(&t);
    stream_free(&st);

    char *exact = malloc(LOGREAD_LINE_MAX + 2);
    assert_non_null(exact);
    exact[0] = '#';
    memset(exact + 1, 'x', LOGREAD_LINE_MAX - 1);
    strcpy(exact + LOGREAD_LINE_MAX, "\n");
    assert_int_equal(stream_init(&st, ids2, 2, END, 1000), 0);
    assert_int_equal(read_text(exact, strlen(exact), &st, &ls, err, sizeof err), 0);
    assert_int_equal(ls.skipped, 1);
    stream_free(&st);
    free(exact);
}

static void test_logread_empty_file(void **state)
{
    struct stream st;
    struct logread_stats ls;
    char err[256] = "";

    (void)state;
    memset(&ls, 0xA5, sizeof ls);
    assert_int_equal(stream_init(&st, ids2, 2, END, 1000), 0);
    assert_int_equal(read_text("", 0, &st, &ls, err, sizeof err), 0);
    assert_int_equal(ls.lines, 0);
    assert_int_equal(ls.frames, 0);
    assert_int_equal(ls.skipped, 0);
    assert_int_equal(ls.fd_frames, 0);
    assert_int_equal(st.g[0].n + st.g[1].n, 0);
    assert_false(st.ended);
    stream_free(&st);
}

#define SCENE_TEXT                                                                                 \
    "[scene]\nrate = 200 Hz\nduration = 10 s\nseed = 3\n"                                          \
    "[gyro X]\nN = 0.05 deg/sqrt(s)\nbias = 0.3 deg/s\n"                                           \
    "[gyro Y]\ncan_id = 0x300\nK = 0.01 deg/s/sqrt(s)\n"

/* Write the run as gyro-sim --out does (t0 + k tau0, 6 digits), feed it directly too. */
static void test_logread_gyro_sim_log_round_trips(void **state)
{
    struct scene sc;
    char err[256] = "";
    struct stream direct, st;
    struct logread_stats ls;
    uint8_t out[SCENE_MAX_GYROS][FRAME_DLC];
    char path[] = "/tmp/gb_logread_XXXXXX";
    char line[CANLOG_LINE_MAX];
    uint32_t ids[SCENE_MAX_GYROS];
    uint64_t frames = 0;

    (void)state;
    assert_int_equal(scene_parse(SCENE_TEXT, "rt.ini", &sc, err, sizeof err), 0);
    assert_int_equal(sc.samples, 2000);
    for (size_t i = 0; i < sc.ngyros; i++)
        ids[i] = sc.gyro[i].can_id;
    assert_int_equal(stream_init(&direct, ids, sc.ngyros, sc.end_id, sc.samples + 256), 0);
    assert_int_equal(stream_init(&st, ids, sc.ngyros, sc.end_id, sc.samples + 256), 0);
    direct.seq_starts_at_zero = st.seq_starts_at_zero = true;

    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *w = fdopen(fd, "w");
    assert_non_null(w);
    struct simrun *r = simrun_create(&sc, sc.seed, false, NULL, 0);
    assert_non_null(r);
    for (uint64_t k = 0;; k++) {
        bool end = simrun_step(r, out, NULL) != 0;
        size_t n = end ? 1 : sc.ngyros;
        if (end)
            simrun_end_frame(r, out[0]);
        for (size_t i = 0; i < n; i++) {
            uint32_t id = end ? sc.end_id : sc.gyro[i].can_id;
            long double t = 1700000000.0L + (long double)k * (long double)sc.tau0_s;
            struct canlog_frame f = {.kind = CANLOG_DATA, .can_id = id, .len = FRAME_DLC};
            f.sec = (uint64_t)t;
            f.nsec = (uint32_t)((t - (long double)f.sec) * 1e6L) * 1000u;
            strcpy(f.iface, "vcan0");
            memcpy(f.data, out[i], FRAME_DLC);
            int len = canlog_format(&f, line, sizeof line);
            assert_true(len > 0);
            assert_int_equal(fwrite(line, 1, (size_t)len, w), (size_t)len);
            struct timespec ts = {.tv_sec = (time_t)f.sec, .tv_nsec = (long)f.nsec};
            assert_int_equal(stream_feed(&direct, id, out[i], FRAME_DLC, &ts), 0);
            frames++;
        }
        if (end)
            break;
    }
    simrun_destroy(r);
    assert_int_equal(fclose(w), 0);

    FILE *f = fopen(path, "r");
    assert_non_null(f);
    assert_int_equal(logread_stream(f, path, &st, &ls, err, sizeof err), 0);
    fclose(f);
    assert_int_equal(unlink(path), 0);
    assert_int_equal(ls.frames, frames);
    assert_int_equal(ls.lines, frames);
    assert_int_equal(frames, 2 * sc.samples + 1);
    assert_true(st.ended);
    assert_int_equal(st.end.ngyros, 2);
    assert_int_equal(st.end.samples, sc.samples);
    assert_int_equal(stream_finish(&st), 0);
    assert_int_equal(stream_finish(&direct), 0);
    assert_int_equal(st.foreign + st.error_frames + st.remote_frames, 0);
    for (size_t i = 0; i < sc.ngyros; i++) {
        const struct stream_gyro *a = &st.g[i], *b = &direct.g[i];
        assert_int_equal(a->frames, sc.samples);
        assert_int_equal(a->lost + a->duplicates + a->crc_errors + a->bad_frames, 0);
        assert_int_equal(a->n, sc.samples);
        assert_int_equal(b->n, sc.samples);
        assert_memory_equal(a->counts, b->counts, a->n * sizeof a->counts[0]);
        assert_int_equal(a->first_ts.tv_sec, b->first_ts.tv_sec);
        assert_int_equal(a->first_ts.tv_nsec, b->first_ts.tv_nsec);
        assert_int_equal(a->last_ts.tv_sec, b->last_ts.tv_sec);
        assert_int_equal(a->last_ts.tv_nsec, b->last_ts.tv_nsec);
    }
    /* the bias shows: gyro X's mean is near 0.3 deg/s / LSB = 4.1 counts */
    double sum = 0;
    for (size_t k = 0; k < st.g[0].n; k++)
        sum += st.g[0].counts[k];
    assert_abs(sum / (double)st.g[0].n, 0.3 / sc.gyro[0].lsb_dps, 0.5);
    stream_free(&st);
    stream_free(&direct);
}

/* candump -L lines of J1939 ARI (29-bit ids, 8 hex digits) decoded per axis, with a gap
 * found from the log's timestamps and the end-of-run shortfall. */
static void test_logread_candump_ari_lines(void **state)
{
    static const char text[] =
        "(1000.000000) vcan0 0CF02A80#FFFFFFFF4083CF0A\n" /* j1939.h's example: yaw 12.5 */
        "(1000.010000) vcan0 0CF02A80#FFFFFFFFFF7CCF0A\n" /* yaw -0.0078125: 0x7CFF */
        "(1000.040000) vcan0 18F02A80#FFFFFFFF007DCF0A\n" /* 3 periods later, priority 6 */
        "(1000.040100) vcan0 0CF02A81#FFFFFFFF007DCF0A\n" /* another SA: foreign */
        "(1000.050000) vcan0 24F#4501060000000000\n";     /* end of run, CRC wrong */
    const uint32_t ids[] = {CAN_EFF_FLAG | 0x0CF02A80u};
    struct stream st;
    struct logread_stats ls;
    char err[256] = "";
    (void)state;

    assert_int_equal(stream_init(&st, ids, 1, END, 100), 0);
    assert_int_equal(stream_set_ari(&st, 0, J1939_YAW), 0);
    st.ari_period_s = 0.01;
    assert_int_equal(read_text(text, sizeof text - 1, &st, &ls, err, sizeof err), 0);
    assert_int_equal(ls.frames, 5);
    assert_int_equal(stream_finish(&st), 0); /* no valid end-of-run frame: the gap stays */
    const struct stream_gyro *g = &st.g[0];
    assert_int_equal(g->n, 5);
    assert_int_equal(g->counts[0], 1600);
    assert_int_equal(g->counts[1], -1);
    assert_int_equal(g->counts[2], AVAR_MISSING);
    assert_int_equal(g->counts[3], AVAR_MISSING);
    assert_int_equal(g->counts[4], 0);
    assert_int_equal(g->lost, 2);
    assert_int_equal(g->lost_by_time, 2);
    assert_int_equal(st.foreign, 2); /* SA 0x81, and the end frame with a bad CRC */
    assert_false(st.ended);
    stream_free(&st);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_logread_candump_ari_lines),
        cmocka_unit_test(test_logread_frames_fed),
        cmocka_unit_test(test_logread_skipped_lines),
        cmocka_unit_test(test_logread_fd_error_remote_counted),
        cmocka_unit_test(test_logread_malformed_line_names_it),
        cmocka_unit_test(test_logread_truncated_last_line),
        cmocka_unit_test(test_logread_nul_byte_names_line),
        cmocka_unit_test(test_logread_long_line_rejected),
        cmocka_unit_test(test_logread_stop_flag),
        cmocka_unit_test(test_logread_empty_file),
        cmocka_unit_test(test_logread_gyro_sim_log_round_trips),
    };
    gsl_set_error_handler_off();
    return cmocka_run_group_tests_name("logread", tests, NULL, NULL);
}
