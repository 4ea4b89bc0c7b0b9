/*
 * simopts.c - gyro-sim's command line (simopts.h).
 */
#include "sim/simopts.h"

#include <errno.h>
#include <getopt.h>
#include <string.h>

#include "core/busload.h"
#include "core/canlog.h"
#include "core/cli.h"

void simopts_usage(FILE *f)
{
    fprintf(f,
            "usage: gyro-sim SCENE.ini (--iface IFACE | --out FILE) [options]\n"
            "  -i, --iface IFACE   send on a SocketCAN interface, paced in real time\n"
            "  -o, --out FILE      write a candump -L log instead ('-' = stdout)\n"
            "      --seed N        seed of the run (default: the scene's); printed\n"
            "      --fast          no pacing: as fast as the bus takes frames (none lost)\n"
            "      --speed X       pace at X times real time (default 1)\n"
            "      --t0 SEC        log timestamps start here (default: now)\n"
            "      --log-iface N   interface name written in the log (default vcan0)\n"
            "      --no-end        do not send the end-of-run frame\n"
            "      --truth FILE    per read and gyro (k = read, t_s = k / read_rate; sample =\n"
            "                      the internal sample it returned, nd = new data), the true\n"
            "                      rate and every injected component of that sample\n"
            "                      (CSV: " SIMOPTS_TRUTH_COLUMNS ")\n"
            "      --bitrate BPS   bus bit rate for the load check: 500000, 250k, '500 kbit/s'\n"
            "                      (default: the controller's, else the scene's bitrate);\n"
            "                      a scene above 80 %% worst-case load is refused on a bus\n"
            "      --fault SPEC    inject faults (repeatable; comma-separated): drop=P,\n"
            "                      burst=L@K (reads K..K+L-1 dropped), dup=P, reorder=P (a\n"
            "                      frame sent after the next one), corrupt=P (one bit flipped),\n"
            "                      stuck=GYRO@K+N (frame of read K-1 repeated, ND = 0, for N\n"
            "                      reads), errframes=N (CAN error frames), foreign=P (a frame\n"
            "                      of an unused id after a read); P per frame, seeded by --seed\n"
            "  -q, --quiet         no summary on stderr\n"
            "  -h, --help, --version\n"
            "exit: 0 done, 2 usage/scene error (also: too heavy for the bus), 3 I/O or bus error\n"
            "example: gyro-sim config/quick.ini --iface vcan0 --seed 7\n");
}

enum {
    OPT_SEED = 256,
    OPT_FAST,
    OPT_SPEED,
    OPT_T0,
    OPT_LOGIF,
    OPT_NOEND,
    OPT_VERSION,
    OPT_BITRATE,
    OPT_TRUTH,
    OPT_FAULT
};

static int simopts_option(void *arg_cf, int c, const char *arg, struct cli_why *why)
{
    struct simopts *cf = arg_cf;

    switch (c) {
    case 'i':
        cf->iface = arg;
        return 0;
    case 'o':
        cf->out = arg;
        return 0;
    case 'q':
        cf->quiet = 1;
        return 0;
    case OPT_SEED:
        cf->has_seed = 1;
        return cli_u64(arg, &cf->seed, why);
    case OPT_FAST:
        cf->fast = 1;
        return 0;
    case OPT_SPEED:
        cf->has_speed = 1;
        return cli_double(arg, 1e-3, 1e6, &cf->speed, why);
    case OPT_T0:
        cf->has_t0 = 1;
        return cli_quantity(arg, UNIT_TIME, 0, 1e10, &cf->t0, why);
    case OPT_LOGIF:
        cf->log_iface = arg;
        return strlen(arg) < CANLOG_IFNAME_MAX
                   ? 0
                   : cli_why_set(why, "'%s' is longer than %d characters", arg,
                                 CANLOG_IFNAME_MAX - 1);
    case OPT_NOEND:
        cf->no_end = 1;
        return 0;
    case OPT_BITRATE:
        return busload_parse_bitrate(arg, &cf->bitrate)
                   ? cli_why_set(why,
                                 "'%s' is not a bit rate from 10 kbit/s to 1 Mbit/s "
                                 "(500000, 250k, '500 kbit/s')",
                                 arg)
                   : 0;
    case OPT_TRUTH:
        cf->truth = arg;
        return 0;
    case OPT_FAULT: {
        char msg[FAULT_ERR_MSG];
        int err = fault_parse(arg, &cf->fault, msg, sizeof msg);
        /* fault_parse()'s messages begin with the option's name: said once */
        size_t skip = strncmp(msg, "--fault: ", 9) == 0 ? 9 : 0;
        return err ? cli_why_set(why, "%s", msg + skip) : 0;
    }
    default:
        return -EINVAL;
    }
}

/* One SCENE, and exactly one of --iface, --out. */
static int simopts_operands(void *arg_cf, int argc, char **argv, int first)
{
    struct simopts *cf = arg_cf;
    if (first + 1 != argc || (!cf->iface == !cf->out)) {
        fprintf(stderr, "gyro-sim: need one SCENE and exactly one of --iface, --out\n");
        return -EINVAL;
    }
    if (cf->fast && cf->has_speed) {
        fprintf(stderr, "gyro-sim: --fast and --speed: unpaced (--fast) or paced at X times "
                        "real time (--speed X), give one\n");
        return -EINVAL;
    }
    cf->scene_path = argv[first];
    return 0;
}

static const struct option simopts_longopts[] = {{"iface", required_argument, 0, 'i'},
                                                 {"out", required_argument, 0, 'o'},
                                                 {"quiet", no_argument, 0, 'q'},
                                                 {"help", no_argument, 0, 'h'},
                                                 {"seed", required_argument, 0, OPT_SEED},
                                                 {"fast", no_argument, 0, OPT_FAST},
                                                 {"speed", required_argument, 0, OPT_SPEED},
                                                 {"t0", required_argument, 0, OPT_T0},
                                                 {"log-iface", required_argument, 0, OPT_LOGIF},
                                                 {"no-end", no_argument, 0, OPT_NOEND},
                                                 {"version", no_argument, 0, OPT_VERSION},
                                                 {"bitrate", required_argument, 0, OPT_BITRATE},
                                                 {"truth", required_argument, 0, OPT_TRUTH},
                                                 {"fault", required_argument, 0, OPT_FAULT},
                                                 {0, 0, 0, 0}};

void simopts_init(struct simopts *cf)
{
    *cf = (struct simopts){.speed = 1.0};
}

int simopts_parse(int argc, char **argv, struct simopts *cf)
{
    static const int repeatable[] = {OPT_FAULT, 0};
    static const struct cli cl = {.prog = "gyro-sim",
                                  .shortopts = "i:o:qh",
                                  .longopts = simopts_longopts,
                                  .version = OPT_VERSION,
                                  .usage = simopts_usage,
                                  .option = simopts_option,
                                  .operands = simopts_operands,
                                  .hint = "see --help",
                                  .usage_on_error = 1,
                                  .repeatable = repeatable};
    return cli_parse(&cl, argc, argv, cf);
}
