/*
 * scene.h - a scene: the gyros of one bench run, their noise terms and device settings,
 * read from an INI file. Only the terms a scene names exist: nothing else is simulated
 * or fitted.
 *
 *   [scene]
 *   name     = quick                ; default: the file's base name
 *   rate     = 256 Hz               ; or smpl_prd = 0x0001 (datasheet time base), not both
 *   duration = 2 min                ; record length
 *   seed     = 1                    ; default seed (gyro-sim --seed overrides)
 *   end_id   = 0x24F                ; id of the end-of-run frame
 *   bitrate  = 500 kbit/s           ; CAN bit rate of the bus (default 500 kbit/s),
 *                                   ; 10 kbit/s..1 Mbit/s; gyro-sim checks the
 *                                   ; worst-case bus load against it (busload.h)
 *   fd_data_bitrate = 2 Mbit/s      ; CAN FD data-phase bit rate (BRS) for the bus
 *                                   ; budget of fd-batch gyros (default 2 Mbit/s,
 *                                   ; 10 kbit/s..8 Mbit/s)
 *   read_rate = 50 Hz               ; host read rate (default: rate); rate / read_rate
 *                                   ; at most 128; above rate, reads repeat samples
 *
 *   [gyro X]                        ; one section per gyro, name after "gyro "
 *   can_id     = 0x250              ; default 0x250 + index
 *   range      = 320 deg/s          ; 80, 160 or 320 deg/s (default 320)
 *   saturation = 4368 LSB           ; |counts| limit, over-range bit set (default 4368)
 *   filter     = 0                  ; SENS_AVG M, 2^M taps (default 0: no averaging)
 *   temperature = 25 degC           ; constant temperature (default 25 degC)
 *   bias       = 0.01 deg/s         ; constant bias (zero offset); absent = none
 *   N = 0.05 deg/sqrt(s)            ; each term present only when written
 *   K = 0.01 deg/s/sqrt(s)
 *   B = 0.014 deg/s
 *   R = 1e-4 deg/s^2
 *   Q = 0.006 deg
 *   G = 0.005 deg/s 20 s            ; first-order Gauss-Markov bias: sigma (stationary
 *                                   ; sd, a rate unit) and correlation time Tc (a time)
 *   V = 0.2 deg/s 12.5 Hz           ; vibration: PEAK amplitude (a rate unit, not RMS)
 *                                   ; and frequency (a frequency, below rate/2)
 *   profile    = sine 5 deg/s 1 Hz  ; true rate the gyro is turned at (sim/profile.h
 *                                   ; has the grammar); default "": zero rate
 *   b_generator = gm                ; how B is generated: gm (sum of Gauss-Markov
 *                                   ; processes, default) or kasdin (Kasdin 1/f filter)
 *   temperature_slope = 0.5 degC/min ; linear ramp from temperature (default 0)
 *   tempco       = 0.01 deg/s/degC  ; bias temperature coefficient: + tempco (T - 25 degC)
 *   scale_error  = 0.5 %            ; rate (1 + e)
 *   asymmetry    = 0.2 %            ; (1 + a/2) for rate > 0, (1 - a/2) for rate < 0
 *   nonlinearity = 0.1 %FS          ; largest deviation from the best-fit line, of FS
 *   gyro_scale   = 0x0800           ; GYRO_SCALE register, 0x0800 = x1.0 (default)
 *   gyro_off     = 12 LSB           ; GYRO_OFF register, 0.018315 deg/s per LSB (default 0)
 *   format         = raw            ; raw (the raw-mirror frame, default), j1939 (ARI) or
 *                                   ; fd-batch (CAN FD frames of `batch` samples)
 *   batch          = 8              ; format = fd-batch: samples per frame, 1..26
 *                                   ; (default 8; frame.h); no read_rate then
 *   j1939_axis     = yaw            ; format = j1939: pitch, roll or yaw (required)
 *   j1939_sa       = 0x80           ; format = j1939: source address 0..0xFD (default 0x80)
 *   j1939_priority = 3              ; format = j1939: 0..7 (default 3, the ARI default)
 *   id_format      = standard       ; raw format: standard (11-bit can_id, default) or
 *                                   ; extended (29-bit, can_id up to 0x1FFFFFFF)
 *   housekeeping   = 1 Hz           ; raw format: a housekeeping frame (frame.h) at this
 *                                   ; rate (absent: none); at most read_rate
 *   housekeeping_id = 0x260         ; its id (default can_id + 0x10), same id_format
 *   alarm1         = 100 deg/s      ; ALM_MAG1 on the rate output: STATUS alarm 1 (frame
 *                                   ; byte 5 bit 6) and EA while |GYRO_OUT| x LSB > 100
 *                                   ; deg/s; alarm2 likewise (bit 7); default: off
 *   supply         = 5.0 V          ; SUPPLY_OUT (default 5.0 V, 0..7.4999 V); below
 *                                   ; 4.75 V / above 5.25 V sets STATUS bit 0 / 1 (EA)
 *   aux_adc        = 0 V            ; AUX_ADC (default 0 V, 0..2.4999 V)
 *
 * J1939 ARI (format = j1939, j1939.h): the gyros with the same j1939_sa share one ARI
 * message (29-bit id j1939_priority << 26 | 61482 << 8 | j1939_sa), one axis each (the
 * others sent as not available, FOM 3); one ARI per internal sample, so the scene's rate
 * is the ARI rate (the PGN's nominal period is 10 ms = 100 Hz; other rates are sent as
 * asked). Checks: the j1939_* keys only with format = j1939; j1939_axis required there;
 * no can_id there (the id is the J1939 one); one gyro per SA and axis; one priority per SA.
 *
 * Ids: every id the scene sends is distinct: raw (can_id), housekeeping, end_id and ARI
 * ids (an 11-bit and a 29-bit id of the same number are different ids). The housekeeping
 * frame goes out with the read j = 0, P, 2P, ... (P = round(read_rate / housekeeping)),
 * after that read's raw frame: its rate is read_rate / P.
 *
 * The device error keys are optional and neutral when absent (sim/adis.h has the model
 * and its order: errors on the physical rate, tempco, SENS_AVG, GYRO_SCALE, GYRO_OFF,
 * rounding, saturation). Their units, read by scene_keys.c's own small table (units.c has no
 * such kinds): temperature_slope degC/s, degC/min, degC/h; tempco deg/s/degC, dps/degC,
 * deg/h/degC; scale_error and asymmetry %, ppm; nonlinearity %FS. A UTF-8 "°" reads as
 * "deg" and blanks in the unit are ignored, as in units.c. Ranges: |scale_error| < 50 %,
 * |asymmetry| < 50 %, nonlinearity 0..10 %FS, |tempco| < 1 deg/s/degC; gyro_off an
 * integer -2048..2047 LSB (signed decimal); gyro_scale an integer 0..0x0FFF (4095),
 * decimal or 0x hex, no unit; temperature_slope finite, and the temperature at the last
 * sample (temperature + slope (samples - 1) tau0) must fit TEMP_OUT like temperature.
 *
 * G and V take two quantities separated by blanks (the second starts at the first blank
 * followed by a digit, '.', '+' or '-'), both > 0. V's frequency must be below the
 * Nyquist frequency rate/2 (a sampled sinusoid above it is its alias): checked after the
 * last line, the error names the V line.
 * read_rate (core/readout.h has the rule): read j at j / read_rate returns the newest
 * internal sample K(j) = floor(j rate / read_rate), ND = 1 iff it is new since the previous
 * read, the sequence counter stays the internal sample's. Frames go out at read_rate (one
 * per read and gyro: the bus load and the pacing follow it). The analyzer's record is the
 * reads at tau0 = 1 / read_rate when read_rate < rate, else the internal samples (the
 * repeated ND = 0 reads dropped). reads = the reads that return one of the record's
 * samples (readout_reads(): 75000 for 25 min of 256 SPS read at 50 Hz).
 *
 * Coefficients are written as their square roots with a unit (the paper's Table 1 gives
 * squares; config/seed-imu.ini shows both).
 *
 * Syntax (inih): ';' or '#' starts a comment line, " ;" an inline comment; "key: value"
 * works too; leading blanks are ignored (an indented line is never a continuation of the
 * previous value); lines are at most 198 characters. Keys and section words are
 * case-sensitive. Scene and gyro names are 1..63 of A-Z a-z 0-9 _ . - (gyro names at
 * most 44, inih's section limit). An empty [gyro NAME] section is a gyro without terms.
 * Integers (can_id, end_id, smpl_prd, filter, seed) are decimal or 0x hex, no sign.
 * profile is stored verbatim, blanks trimmed at both ends, at most SCENE_PROFILE_MAX - 1
 * characters, not parsed here (the simulator does, with profile_parse()); an inline
 * comment (" ;") ends it as for any value, and "profile =" is the same as no profile.
 * b_generator is the word gm or kasdin, exactly; it may be given without a B term.
 * smpl_prd: bit 7 selects the time base t_B = 1.953 ms (0) or 60.54 ms (1), bits 6:0
 * are N_S, tau0 = t_B (N_S + 1). temperature must fit TEMP_OUT (about -272..+322 degC).
 *
 * Errors name the file, the line and the key:
 *   "config/x.ini:12: N = '0.05 deg/s': unknown unit for an angle random walk; write e.g.
 *    0.05 deg/sqrt(s)"
 */
#ifndef GB_SCENE_H
#define GB_SCENE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "core/terms.h"

#define SCENE_MAX_GYROS           16
#define SCENE_NAME_MAX            64
#define SCENE_ERR_MAX             1024 /* the origin (< SCENE_ORIGIN_MAX) and a section's key list */
#define SCENE_PROFILE_MAX         128
#define SCENE_ORIGIN_MAX          512
#define SCENE_DEFAULT_BATCH       8u
#define SCENE_HOUSEKEEPING_OFFSET 0x10u /* default housekeeping_id = can_id + 0x10 */

/** How the bias instability (B) is generated. */
enum scene_b_generator {
    SCENE_B_GM = 0, /* sum of Gauss-Markov processes, one per decade (the default) */
    SCENE_B_KASDIN, /* Kasdin's 1/f (flicker) generator */
};

/** What a gyro's samples are sent as. */
enum scene_format {
    SCENE_FMT_RAW = 0,  /* the raw-register mirror frame, one per gyro (frame.h) */
    SCENE_FMT_J1939,    /* SAE J1939 ARI, one message per source address (j1939.h) */
    SCENE_FMT_FD_BATCH, /* CAN FD batch frames of `batch` samples (frame.h) */
};

/** One gyro of a scene. */
struct scene_gyro {
    char name[SCENE_NAME_MAX];
    uint32_t can_id;         /* 11-bit (raw format; unused by format = j1939) */
    unsigned range_code;     /* FRAME_RANGE_80/160/320 */
    double lsb_dps;          /* GYRO_OUT LSB, deg/s */
    int sat_counts;          /* saturation limit, LSB (1..8191) */
    unsigned filter_m;       /* 0..7 */
    double temp_c;           /* degC */
    unsigned terms;          /* TERM_BIT() mask of the terms present */
    double coef[TERM_COUNT]; /* coefficients, terms.h units; 0 when absent */
    struct term_shape shape; /* G's Tc (s) and V's frequency (Hz); 0 when absent */
    bool has_bias;
    double bias_dps;                 /* constant bias, deg/s */
    int line;                        /* line of the [gyro ...] header, for messages */
    char profile[SCENE_PROFILE_MAX]; /* profile text verbatim (trimmed); "" = zero rate */
    int profile_line;                /* line of the profile key, 0 when absent */
    enum scene_b_generator b_generator;
    /* device errors (sim/adis.h); the defaults are neutral */
    double temp_slope_c_per_s; /* degC/s, 0 = constant temperature */
    double tempco_dps_per_c;   /* deg/s per degC */
    double scale_error;        /* fraction */
    double asymmetry;          /* fraction */
    double nonlinearity;       /* fraction of full scale */
    unsigned gyro_scale;       /* GYRO_SCALE register, default 0x0800 (x1.0) */
    int gyro_off;              /* GYRO_OFF register, LSB, default 0 */
    /* output format (core/frame.h, core/j1939.h) */
    enum scene_format format; /* SCENE_FMT_RAW (default) or SCENE_FMT_J1939 */
    unsigned j1939_axis;      /* J1939_PITCH/ROLL/YAW (format = j1939) */
    unsigned j1939_sa;        /* source address, default 0x80 */
    unsigned j1939_priority;  /* 0..7, default 3 */
    bool extended;            /* id_format = extended: can_id and housekeeping_id 29-bit */
    bool has_housekeeping;    /* housekeeping given */
    double housekeeping_hz;   /* housekeeping frame rate, Hz */
    uint32_t housekeeping_id; /* 0: can_id + SCENE_HOUSEKEEPING_OFFSET */
    double supply_v;          /* SUPPLY_OUT, V (default 5.0) */
    double alarm_dps[2];      /* alarm1/alarm2: magnitude alarms on the rate, deg/s; 0 = off */
    double aux_adc_v;         /* AUX_ADC, V (default 0) */
    unsigned batch;           /* format = fd-batch: samples per frame, 1..26 (default 8) */
};

/** A whole scene. */
struct scene {
    char name[SCENE_NAME_MAX];
    double tau0_s;     /* sample period, s */
    double rate_hz;    /* 1 / tau0_s */
    unsigned smpl_prd; /* SMPL_PRD register value when the rate came from it, else 0 */
    double duration_s;
    uint64_t samples; /* per gyro: floor(duration_s / tau0_s + 0.5) */
    uint64_t seed;
    uint32_t end_id;
    double bitrate_bps;         /* CAN bit rate, bit/s (default 500e3) */
    double read_rate_hz;        /* host read rate, Hz (default rate_hz) */
    double read_tau_s;          /* 1 / read_rate_hz */
    double fd_data_bitrate_bps; /* CAN FD data-phase bit rate (BRS), bit/s (default 2e6) */
    uint64_t reads;             /* host reads per gyro: frames sent (readout_reads(samples)) */
    size_t ngyros;
    struct scene_gyro gyro[SCENE_MAX_GYROS];
    char origin[SCENE_ORIGIN_MAX];   /* the file (or origin) the scene came from */
    char base_dir[SCENE_ORIGIN_MAX]; /* its directory: relative paths in the scene (profile
                                        files) are relative to it; "." for a bare name */
};

/**
 * scene_load() - read and validate a scene file.
 * Return: 0; -ENOENT/-EACCES/-EISDIR/... (negative errno) when the file cannot be read;
 * -EFBIG for a file larger than 1 MiB; -EINVAL for any content error (a NUL byte too).
 * On error, @err (size @errsz, may be NULL) holds one message "PATH:LINE: what is wrong"
 * (or "PATH: what is wrong" when no line applies); on success it holds "". On error the
 * content of @sc is unspecified (nothing is allocated, nothing leaks).
 * Checks: known sections and keys only; every quantity with a unit of the right kind;
 * finite, positive coefficients at most a sane bound (N, K 100; B, G, V 320 deg/s; R 100
 * deg/s^2; Q 100 deg; G's Tc and V's frequency 1e9; bias: any finite value); messages
 * write bytes outside printable ASCII as \xNN; rate > 0 and <= 8192 Hz; one
 * of rate and smpl_prd (0..0xFF), not both; duration required, 16..1e9 samples; range
 * 80, 160 or 320 deg/s; saturation 1..8191 LSB; filter 0..7; at least one gyro, at most
 * SCENE_MAX_GYROS; unique gyro names and CAN ids; ids <= 0x7FF and != end_id; bitrate
 * 10 kbit/s..1 Mbit/s; read_rate > 0 and <= 8192 Hz, rate / read_rate <= 128, at most
 * 1e9 reads; profile at most SCENE_PROFILE_MAX - 1 characters; b_generator gm
 * or kasdin; the device error keys within the ranges above; G and V two quantities > 0,
 * V's frequency below rate/2 (and below read_rate/2); no duplicated keys or sections.
 */
int scene_load(const char *path, struct scene *sc, char *err, size_t errsz);

/**
 * scene_parse() - as scene_load() on a string; @origin names it in messages and gives the
 * default scene name (its base name without ".ini"; NULL: "scene").
 * Return: 0, -EINVAL (content, or NULL @text/@sc) or -ENOMEM.
 */
int scene_parse(const char *text, const char *origin, struct scene *sc, char *err, size_t errsz);

/** scene_decimates() - true when the host reads slower than the internal rate (r > 1). */
bool scene_decimates(const struct scene *sc);

/**
 * scene_record_tau0() - the sample period of the analyzer's record, s: read_tau_s when the
 * scene decimates, else tau0_s (reads at or above the internal rate: one entry per
 * internal sample).
 */
double scene_record_tau0(const struct scene *sc);

/** scene_record_len() - entries of that record per gyro: reads or samples, as above. */
uint64_t scene_record_len(const struct scene *sc);

/** scene_find_gyro_name() - the gyro with this name, or NULL. */
const struct scene_gyro *scene_find_gyro_name(const struct scene *sc, const char *name);

/** One J1939 ARI message of a scene: a source address and its gyro per axis. */
struct scene_ari {
    unsigned sa, priority;
    int gyro[3]; /* index of the gyro of J1939_PITCH/ROLL/YAW, -1 when none */
};

/**
 * scene_ari_messages() - the ARI messages of the scene's format = j1939 gyros, one per
 * distinct j1939_sa, in the order of their first gyro, into @msg (SCENE_MAX_GYROS long).
 * Return: how many (0 when no gyro is j1939, or @sc or @msg is NULL).
 */
size_t scene_ari_messages(const struct scene *sc, struct scene_ari *msg);

/**
 * scene_gyro_id() - the id gyro @g's samples are sent on, as frame.h takes it: can_id
 * (FRAME_ID_EXT set with id_format = extended), or FRAME_ID_EXT | its J1939 ARI id.
 */
uint32_t scene_gyro_id(const struct scene_gyro *g);

/**
 * scene_housekeeping_period() - P: gyro @g sends its housekeeping frame with the reads
 * 0, P, 2P, ...: round(read_rate / housekeeping), at least 1; 0 without housekeeping.
 */
uint64_t scene_housekeeping_period(const struct scene *sc, const struct scene_gyro *g);

/** scene_gyro_housekeeping_id() - the housekeeping frame's id (FRAME_ID_EXT as above). */
uint32_t scene_gyro_housekeeping_id(const struct scene_gyro *g);

/** scene_find_gyro() - the raw-format gyro with this id (scene_gyro_id()), or NULL. */
const struct scene_gyro *scene_find_gyro(const struct scene *sc, uint32_t can_id);

#endif
