#!/usr/bin/env python3
"""Writes a tiny forager-bupimo recording for package checks: N grey W x H PNG frames (written
without any image library) and readings.jsonl at 10 Hz with zero proximity readings.

    scripts/synthetic_recording.py DIR [N=2] [W=64] [H=48]

Used by scripts/package_robot.sh and scripts/package_sim.sh (forager-bupimo --replay DIR)."""
import os
import struct
import sys
import zlib


def png(path, w, h, bgr=(90, 90, 90)):
    raw = b"".join(b"\x00" + bytes(bgr[::-1]) * w for _ in range(h))

    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def main():
    rec = sys.argv[1]
    given = [int(a) for a in sys.argv[2:5]]
    n, w, h = given + [2, 64, 48][len(given):]
    os.makedirs(rec + "/frames", exist_ok=True)
    with open(rec + "/readings.jsonl", "w") as r:
        for i in range(n):
            png("%s/frames/%06d.png" % (rec, i), w, h)
            r.write('{"t": %.1f, "frame": "frames/%06d.png", "proximity": [0, 0, 0, 0]}\n'
                    % (0.1 * i, i))


if __name__ == "__main__":
    main()
