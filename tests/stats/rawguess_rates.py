#!/usr/bin/env python3
# rawguess_rates.py - how often the raw-format detector (analysis/rawguess.h) flags true
# and misread records: RUNS seeded draws (default 300) of a 4096-sample rate record (mean
# 0, +-300 or +-1 deg/s, sd 1e-3 .. 10 deg/s, half quantized to 0.07326 deg/s) and of an
# s16 count record (mean +-8000 or +-32000, sd 0.3 .. 300), each read by gyro-analyze as
# true f64, f32 as f64, true s16, f32 as s16. Prints how many runs said "looks like f32".
#   nice -n 10 python3 tests/stats/rawguess_rates.py [RUNS]     (~2 min for 300 on a quiet machine)
import os, random, struct, subprocess, sys, tempfile

A = os.environ.get("GB_BIN", "bin") + "/gyro-analyze"
runs = int(sys.argv[1]) if len(sys.argv) > 1 else 300
d = tempfile.mkdtemp()
flag = {"f64": 0, "f32 as f64": 0, "s16": 0, "f32 as s16": 0}
for seed in range(runs):
    r = random.Random(seed)
    mean = r.choice([0.0, r.uniform(-300, 300), r.uniform(-1, 1)])
    sd = 10 ** r.uniform(-3, 1)
    x = [mean + sd * r.gauss(0, 1) for _ in range(4096)]
    if r.random() < 0.5:
        x = [0.07326 * round(v / 0.07326) for v in x]
    open(d + "/a.f64", "wb").write(b"".join(struct.pack("<d", v) for v in x))
    open(d + "/a.f32", "wb").write(b"".join(struct.pack("<f", v) for v in x))
    cm = r.uniform(-32000, 32000) if r.random() < 0.5 else r.uniform(-8000, 8000)
    cs = 10 ** r.uniform(-0.5, 2.5)
    c = [max(-32768, min(32767, int(round(cm + cs * r.gauss(0, 1))))) for _ in range(4096)]
    open(d + "/a.s16", "wb").write(b"".join(struct.pack("<h", v) for v in c))
    rate = ["--unit", "deg/s"]
    lsb = ["--unit", "LSB", "--lsb", "0.001"]
    for name, f, fmt, unit in (("f64", "a.f64", "f64", rate), ("f32 as f64", "a.f32", "f64", rate),
                               ("s16", "a.s16", "s16", lsb), ("f32 as s16", "a.f32", "s16", lsb)):
        p = subprocess.run([A, "--raw", d + "/" + f, "--format", fmt] + unit +
                           ["--rate", "100", "--terms", "N", "--bootstrap", "20", "--quiet"],
                           capture_output=True, text=True)
        flag[name] += "looks like f32" in p.stderr
print("%d runs each, flagged 'looks like f32':" % runs, flag)
