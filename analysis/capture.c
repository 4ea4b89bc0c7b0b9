/*
 * capture.c - the receive loop, and gyro-analyze's live capture around it (capture.h).
 */
#include "analysis/capture.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "core/cansock.h"
#include "analysis/progress.h"
#include "analysis/savelog.h"

#define CAPTURE_POLL_MS  100  /* how often the stop flag is looked at */
#define CAPTURE_GRACE_MS 1000 /* after the last sample, how long the end-of-run frame may take */

const char *capture_end_name(enum capture_end e)
{
    static const char *const names[] = {"end-of-run frame", "complete", "idle",
                                        "no frames",        "stopped",  "save failed"};
    return (unsigned)e < sizeof names / sizeof names[0] ? names[e] : "?";
}

static int64_t now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (int64_t)t.tv_sec * 1000 + t.tv_nsec / 1000000;
}

static int feed_batch(struct stream *st, const struct cansock_frame *fr, int n)
{
    for (int i = 0; i < n; i++) {
        int err = (fr[i].fd ? stream_feed_fd : stream_feed)(st, fr[i].can_id, fr[i].data, fr[i].len,
                                                            &fr[i].ts);
        if (err)
            return err;
    }
    return 0;
}

/*
 * 1 when the capture should end now (cs->end says why), else 0. Once every sample has
 * arrived (at @done_ms, -1 not yet) the end-of-run frame is still waited for,
 * CAPTURE_GRACE_MS at most, so that the report can say it was seen; other traffic on the
 * bus does not extend the wait.
 */
static int should_end(const struct stream *st, const struct capture_options *opt,
                      struct capture_stats *cs, int64_t last_ms, int64_t start_ms, int64_t done_ms)
{
    int64_t t = now_ms();
    if (st->ended)
        cs->end = CAPTURE_END_FRAME;
    else if (done_ms >= 0 && t - done_ms >= CAPTURE_GRACE_MS)
        cs->end = CAPTURE_COMPLETE;
    else if (cs->scene_frames && t - last_ms >= opt->idle_ms)
        cs->end = CAPTURE_IDLE;
    else if (!cs->scene_frames && t - start_ms >= opt->start_ms)
        cs->end = CAPTURE_NO_START;
    else
        return 0;
    return 1;
}

int capture_run(int fd, struct stream *st, const struct capture_options *opt,
                volatile sig_atomic_t *stop, struct capture_stats *cs)
{
    struct cansock_frame fr[CANSOCK_BATCH];
    int64_t start = now_ms(), last = start, done = -1;
    unsigned odd = 0;

    *cs = (struct capture_stats){0};
    for (;;) {
        if (stop && *stop) {
            cs->end = CAPTURE_STOPPED;
            break;
        }
        int n = cansock_recv_batch(fd, fr, CANSOCK_BATCH, CAPTURE_POLL_MS, &odd);
        cs->odd = odd;
        if (n == -EINTR)
            continue;
        if (n < 0)
            return n;
        if (n > 0) {
            int hook = opt->on_batch ? opt->on_batch(opt->arg, fr, n) : 0;
            int err = feed_batch(st, fr, n);
            if (err)
                return err;
            cs->frames += (uint64_t)n;
            cs->batches++;
            if (stream_scene_frames(st) > cs->scene_frames) { /* foreign traffic keeps no timer */
                cs->scene_frames = stream_scene_frames(st);
                last = now_ms();
            }
            if (done < 0 && opt->samples && stream_complete(st, opt->samples))
                done = last;
            if (hook) {
                cs->end = CAPTURE_HOOK_FAILED;
                return hook;
            }
        }
        if (opt->on_tick)
            opt->on_tick(opt->arg, st, cs);
        if (should_end(st, opt, cs, last, start, done))
            break;
    }
    return 0;
}

/* ---- the live capture of gyro-analyze ---- */

void capture_ready(int fd)
{
    if (fd < 0)
        return;
    ssize_t w = write(fd, "R", 1);
    (void)w;
    close(fd);
}

/* A warning when a real controller is not error-active (frames may be missing). */
static void check_controller(const char *iface, const struct canif_status *cs, const char *when)
{
    if (cs->state == CANIF_STATE_NA || cs->state == CANIF_ERROR_ACTIVE)
        return;
    fprintf(stderr,
            "gyro-analyze: %s: warning: controller %s %s, tx errors %u, rx errors %u (frames "
            "may be missing)\n",
            iface, canif_state_name(cs->state), when, cs->txerr, cs->rxerr);
}

/* The live capture's hooks: the --save log and the progress line. */
struct live_hooks {
    struct savelog *save; /* NULL: no --save */
    int save_err;         /* its first write error */
    struct progress *pr;  /* NULL: no progress line */
};

static int live_batch(void *arg, const struct cansock_frame *fr, int n)
{
    struct live_hooks *lv = arg;
    if (!lv->save)
        return 0;
    lv->save_err = savelog_write(lv->save, fr, n);
    return lv->save_err;
}

static void live_tick(void *arg, const struct stream *st, const struct capture_stats *cs)
{
    struct live_hooks *lv = arg;
    if (lv->pr)
        progress_update(lv->pr, st, cs, now_ms(), 0);
}

/* The end of the --save log: a message on a write or close error. Return: 0 or 3. */
static int close_save(const struct capture_live_options *opt, struct live_hooks *lv,
                      struct capture_result *res)
{
    if (!lv->save)
        return 0;
    int err = savelog_close(lv->save);
    if (lv->save_err || err) {
        fprintf(stderr,
                "gyro-analyze: %s: cannot write the saved capture: %s (capture stopped after "
                "%llu frames saved; the frames received are analyzed)\n",
                opt->save, strerror(-(lv->save_err ? lv->save_err : err)),
                (unsigned long long)lv->save->frames);
        if (lv->save_err)
            res->partial = "save failed";
        return CAPTURE_IO_ERROR;
    }
    if (!opt->quiet)
        fprintf(stderr, "gyro-analyze: %s: %llu frames saved\n", opt->save,
                (unsigned long long)lv->save->frames);
    return 0;
}

/*
 * The --save log and the socket, opened in that order. Return: the socket, or -1 after a
 * message (nothing left open).
 */
static int open_live(const struct capture_live_options *opt, struct live_hooks *lv,
                     struct savelog *sl)
{
    int err = opt->save ? savelog_open(sl, opt->save, opt->iface) : 0;
    if (err) {
        fprintf(stderr, "gyro-analyze: %s: cannot save the capture: %s\n", opt->save,
                strerror(-err));
        return -1;
    }
    lv->save = opt->save ? sl : NULL;
    int fd = cansock_open(opt->iface, opt->rcvbuf, true);
    if (fd < 0) {
        fprintf(stderr, "gyro-analyze: %s: cannot open CAN socket: %s%s\n", opt->iface,
                strerror(-fd), cansock_hint(fd));
        struct capture_result unused = {0};
        close_save(opt, lv, &unused);
        return -1;
    }
    return fd;
}

/* The progress line, when asked for or on a terminal: NULL when none. */
static struct progress *start_progress(const struct capture_live_options *opt,
                                       const struct scene *sc, const char **names, uint64_t samples,
                                       struct progress *pr)
{
    if (!opt->progress && (opt->quiet || !isatty(STDERR_FILENO)))
        return NULL;
    for (size_t i = 0; i < sc->ngyros; i++)
        names[i] = sc->gyro[i].name;
    progress_init(pr, stderr, names, samples, now_ms());
    return pr;
}

/* What the capture came to, said on stderr. Return: an enum capture_status. */
static int live_status(const struct capture_live_options *opt, const struct capture_stats *cs,
                       int err, int st_save, volatile sig_atomic_t *stop,
                       struct capture_result *res)
{
    if (!opt->quiet)
        fprintf(stderr, "gyro-analyze: %s: %llu frames in %llu batches, ended by %s\n", opt->iface,
                (unsigned long long)cs->frames, (unsigned long long)cs->batches,
                capture_end_name(cs->end));
    if (cs->end == CAPTURE_STOPPED) {
        res->partial = *stop == SIGTERM ? "SIGTERM" : "SIGINT";
        fprintf(stderr, "gyro-analyze: %s: capture stopped by %s: the report is partial\n",
                opt->iface, res->partial);
    }
    if (err && cs->end != CAPTURE_HOOK_FAILED) {
        fprintf(stderr,
                "gyro-analyze: %s: capture failed: %s (the frames received so far "
                "are analyzed)\n",
                opt->iface, strerror(-err));
        return CAPTURE_IO_ERROR;
    }
    if (st_save)
        return st_save;
    if (cs->end == CAPTURE_STOPPED)
        return CAPTURE_PARTIAL;
    return cs->end == CAPTURE_NO_START ? CAPTURE_IO_ERROR : CAPTURE_OK;
}

int capture_live(const struct capture_live_options *opt, const struct scene *sc, struct stream *st,
                 volatile sig_atomic_t *stop, struct capture_result *res)
{
    static struct savelog sl; /* its batch buffer is large */
    struct progress pr;
    const char *names[SCENE_MAX_GYROS];
    struct live_hooks lv = {0};
    struct capture_options co = {.samples = scene_record_len(sc),
                                 .idle_ms = opt->idle_ms,
                                 .start_ms = opt->start_ms,
                                 .on_batch = live_batch,
                                 .on_tick = live_tick,
                                 .arg = &lv};
    struct capture_stats cs;

    int fd = open_live(opt, &lv, &sl);
    if (fd < 0)
        return CAPTURE_UNREADABLE;
    if (canif_status(opt->iface, &res->ctrl) == 0)
        check_controller(opt->iface, &res->ctrl, "before the capture");
    lv.pr = start_progress(opt, sc, names, co.samples, &pr);
    capture_ready(opt->ready_fd);
    int err = capture_run(fd, st, &co, stop, &cs);
    res->drops = cansock_drops(fd);
    cansock_close(fd);
    if (lv.pr) {
        progress_update(lv.pr, st, &cs, now_ms(), 1);
        progress_end(lv.pr);
    }
    int st_save = close_save(opt, &lv, res);
    if (canif_status(opt->iface, &res->ctrl) == 0)
        check_controller(opt->iface, &res->ctrl, "at the end of the capture");
    return live_status(opt, &cs, err, st_save, stop, res);
}
