#!/usr/bin/python3
"""slcan_pty.py - a serial-line CAN adapter's far end for the slcan driver test.

Opens a pseudo-terminal, attaches the kernel's slcan line discipline to its slave side
with can-utils' slcand (interface NAME), then copies everything the driver writes to the
tty (SLCAN ASCII: "C\\r", "S6\\r", "O\\r", "t<id3><len><data>\\r" per frame) into OUT until
it is killed (SIGTERM). No reply is sent: the driver does not wait for one.

usage: slcan_pty.py NAME OUT READY
  READY: a file written once slcand has returned (the interface exists).
"""
import os
import select
import signal
import subprocess
import sys

name, out, ready = sys.argv[1:4]
master, slave = os.openpty()
rc = subprocess.run(["slcand", "-o", os.ttyname(slave), name]).returncode
with open(ready, "w") as f:
    f.write("%d\n" % rc)
if rc != 0:
    sys.exit(1)
stop = False


def on_term(sig, frame):
    global stop
    stop = True


signal.signal(signal.SIGTERM, on_term)
with open(out, "wb") as f:
    while True:
        r, _, _ = select.select([master], [], [], 0.2)
        if r:
            f.write(os.read(master, 65536))
        elif stop:
            break
