/*
 * capture.c - the receive loop (capture.h).
 */
#include "analysis/capture.h"

#include <errno.h>
#include <time.h>

#include "core/cansock.h"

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
    else if (cs->frames && t - last_ms >= opt->idle_ms)
        cs->end = CAPTURE_IDLE;
    else if (!cs->frames && t - start_ms >= opt->start_ms)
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
            last = now_ms();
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
