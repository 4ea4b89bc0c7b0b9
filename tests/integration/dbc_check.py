#!/usr/bin/python3
# dbc_check.py - decode frames through core/gyrobench.dbc with canmatrix (Debian
# python3-canmatrix) and compare every signal with gyro-analyze's own decode
# (--decode-out, analysis/decode.h).
#
#   dbc_check.py DBC DECODE_OUT LOG         frames from a candump -L log
#   dbc_check.py --listen IFACE OUT_LOG N   receive N frames of the DBC's ids with
#                                           python3-can (socketcan) into a candump -L
#                                           style log OUT_LOG, then exit (for the above);
#                                           OUT_LOG.ready appears once the socket is bound
#
# The comparison: the log's frames whose id the DBC defines, in order, are the decode's
# lines one to one (same count, same ids). Per frame: the set of signal names canmatrix
# decodes (the multiplexed GYRO_RATE_* the RANGE_CODE selects) equals the decode's; every
# raw value is equal; every physical value the decode gives (NAME.phys) equals canmatrix's
# within 1e-8 relative: the decode prints 9 significant digits (%.9g), a rounding of at
# most 5e-9 relative, and canmatrix computes raw * factor + offset in exact decimals.
# Prints one summary line; exit 0 when all agree, 1 otherwise (the first mismatches are
# printed), 2 on usage errors.
import sys


def listen(iface, out, count):
    import can

    import socket

    bus = can.interface.Bus(channel=iface, interface="socketcan", fd=True)
    # python is slow in the one-CPU sandbox: a large receive buffer (SO_RCVBUFFORCE as
    # root, else SO_RCVBUF up to rmem_max) keeps the queue from overflowing
    try:
        bus.socket.setsockopt(socket.SOL_SOCKET, 33, 8 << 20)  # SO_RCVBUFFORCE
    except OSError:
        bus.socket.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 8 << 20)
    open(out + ".ready", "w").close()  # bound: the sender may start
    n = 0
    with open(out, "w") as f:
        while n < count:
            m = bus.recv(timeout=30.0)
            if m is None:
                break
            if m.is_error_frame or m.is_remote_frame:
                continue
            ident = ("%08X" if m.is_extended_id else "%03X") % m.arbitration_id
            sep = "##%X" % (1 if m.bitrate_switch else 0) if m.is_fd else "#"
            f.write("(%.6f) %s %s%s%s\n" % (m.timestamp, iface, ident, sep, m.data.hex().upper()))
            n += 1
    bus.shutdown()
    print("listen: %d frames from %s" % (n, iface))
    return 0 if n == count else 1


def parse_log(path):
    for line in open(path):
        parts = line.split()
        if len(parts) < 3:
            continue
        ident, data = parts[2].split("#", 1)
        fd = data.startswith("#")
        if fd:
            data = data[2:]
        yield int(ident, 16), len(ident) == 8, bytes.fromhex(data), fd


def parse_decode(path):
    for line in open(path):
        parts = line.split()
        sig, phys = {}, {}
        for tok in parts[2:]:
            if tok == "invalid":
                sig = None
                break
            name, val = tok.split("=", 1)
            if name.endswith(".phys"):
                phys[name[:-5]] = float(val)
            else:
                sig[name] = int(val)
        yield int(parts[0], 16), len(parts[0]) == 8, parts[1], sig, phys


def check(dbc, decode_out, log):
    import canmatrix
    import canmatrix.formats

    db = canmatrix.formats.loadp_flat(dbc)
    frames = []
    for ident, ext, data, fd in parse_log(log):
        fr = db.frame_by_id(canmatrix.ArbitrationId(ident, extended=ext))
        if fr is not None:
            frames.append((ident, ext, data, fr))
    dec = list(parse_decode(decode_out))
    bad = []
    if len(frames) != len(dec):
        bad.append("%d DBC frames in the log, %d decoded lines" % (len(frames), len(dec)))
    nsig = 0
    kinds = {}
    for k, ((ident, ext, data, fr), (did, dext, kind, sig, phys)) in enumerate(zip(frames, dec)):
        kinds[kind] = kinds.get(kind, 0) + 1
        if (ident, ext) != (did, dext):
            bad.append("frame %d: log id %X, decode id %X" % (k, ident, did))
            continue
        if sig is None:
            bad.append("frame %d (%X): gyro-analyze says invalid" % (k, ident))
            continue
        got = fr.decode(data)
        if set(got) != set(sig):
            bad.append("frame %d (%X): signals %s vs %s" % (k, ident, sorted(got), sorted(sig)))
            continue
        for name, v in got.items():
            nsig += 1
            if int(v.raw_value) != sig[name]:
                bad.append("frame %d (%X) %s: canmatrix raw %s, gyro-analyze %d"
                           % (k, ident, name, v.raw_value, sig[name]))
            if name in phys:
                p = float(v.phys_value)
                if abs(p - phys[name]) > 1e-8 * max(1.0, abs(p)):
                    bad.append("frame %d (%X) %s: canmatrix %.12g, gyro-analyze %.12g"
                               % (k, ident, name, p, phys[name]))
    for b in bad[:10]:
        print("mismatch: " + b)
    print("dbc_check: %d frames (%s), %d signals compared, %d mismatches"
          % (len(frames), ", ".join("%s %d" % kv for kv in sorted(kinds.items())), nsig, len(bad)))
    return 0 if not bad and frames else 1


def main(argv):
    if len(argv) == 5 and argv[1] == "--listen":
        return listen(argv[2], argv[3], int(argv[4]))
    if len(argv) == 4:
        return check(argv[1], argv[2], argv[3])
    print(__doc__ if __doc__ else "usage: see the header", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
