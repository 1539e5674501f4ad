#!/usr/bin/env python3
"""Writes the committed seed corpora of the fuzzers (tests/fuzz/corpus/<target>/).

Run from anywhere: python3 tests/fuzz/make_seeds.py. The seeds are small, valid or nearly valid
inputs in each target's input format (see the comment at the top of each fuzz_*.cc), so that
the fuzzers start from inputs that reach deep into the parsers. Regression inputs for findings
are added by hand next to them (named regress-*).
"""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def crc16(data):
    crc = 0xFFFF
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else (crc << 1)
            crc &= 0xFFFF
    return crc


def frame(kind, seq, payload):
    body = bytes([1, kind, seq & 0xFF, len(payload)]) + payload
    return bytes([0xA5]) + body + struct.pack("<H", crc16(body))


def wheels(left, right, seq):
    return frame(1, seq, struct.pack("<hh", left, right))


def proximity(counts, seq):
    return frame(2, seq, bytes(counts))


def heartbeat(ms, flags, seq):
    return frame(3, seq, struct.pack("<IB", ms, flags))


def chunks(parts, delay=None):
    """[delay][len][bytes]... (delay omitted for the host and Pixy formats)."""
    out = b""
    for i, p in enumerate(parts):
        if delay is not None:
            out += bytes([delay[i % len(delay)]])
        out += bytes([len(p)]) + p
    return out


def write(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


# The Zumo: commands every 100 ms, a replayed older frame, silence, a restarted host.
drive = [wheels(200, 200, s) for s in range(5)]
write("fuzz_zumo_firmware", "drive", chunks(drive, delay=[25]))
write("fuzz_zumo_firmware", "replay",
      chunks([wheels(300, 300, 5), wheels(0, 0, 6)] + [wheels(300, 300, 5)] * 4, delay=[37]))
write("fuzz_zumo_firmware", "wrap",
      chunks([wheels(100, -100, s & 0xFF) for s in range(250, 262)], delay=[20]))
write("fuzz_zumo_firmware", "resync",
      chunks([wheels(50, 50, 200), heartbeat(1, 0, 201), wheels(60, 60, 3)], delay=[10, 255]))
write("fuzz_zumo_firmware", "garbage",
      chunks([b"\x00\xa5\x01\x02", wheels(400, 400, 1)[:-1] + b"\x00", wheels(-400, 0, 2)],
             delay=[5]))

# The Pi: proximity and heartbeats, noise, a corrupted frame.
write("fuzz_zumo_host", "link", chunks([proximity([0, 3, 6, 1], 0), heartbeat(1234, 1, 1),
                                        proximity([6, 6, 6, 6], 2)]))
write("fuzz_zumo_host", "noise", chunks([b"\xff\xa5\x01\x02\x09", proximity([1, 1, 1, 1], 7),
                                         proximity([5, 5, 5, 5], 8)[:-1] + b"\x55"]))
write("fuzz_zumo_host", "split", chunks([heartbeat(7, 0, 3)[:4], heartbeat(7, 0, 3)[4:]]))


def pixy_words(words):
    return b"".join(struct.pack("<H", w & 0xFFFF) for w in words)


def pixy_block(sig, x, y, w, h, angle=None):
    fields = [sig, x, y, w, h] + ([angle & 0xFFFF] if angle is not None else [])
    sync = 0xAA56 if angle is not None else 0xAA55
    return [sync, sum(fields) & 0xFFFF] + fields


def pixy_frame(blocks):
    words = [0xAA55]
    for b in blocks:
        words += b
    return words


frames = pixy_frame([pixy_block(1, 160, 100, 30, 20), pixy_block(2, 10, 190, 4, 4)])
frames += pixy_frame([pixy_block(12, 80, 50, 40, 30, angle=-45)]) + pixy_frame([])
frames += [0xAA55, 0xAA55]
write("fuzz_pixy", "frames", chunks([pixy_words(frames)[i:i + 13]
                                     for i in range(0, len(pixy_words(frames)), 13)]))
write("fuzz_pixy", "swapped", chunks([b"\x00" + pixy_words(frames)]))
bad = pixy_frame([[0xAA55, 0x1234, 1, 2, 3, 4, 5]]) + [0xAA55, 0xAA55]
write("fuzz_pixy", "checksum", chunks([pixy_words(bad)]))

# events.csv: a small complete log, one with quoted details, one with CRLF line ends.
log = ("time_s,robot,event,detail\n"
       "0.000,simbot_0,experiment_start,\n"
       "0.000,simbot_1,experiment_start,\n"
       "0.100,simbot_0,wander_without_puck,\n"
       "1.500,simbot_1,follow_beacon,green\n"
       "3.000,simbot_0,approach_source,\n"
       "4.000,simbot_0,pick_up,\n"
       "6.000,simbot_0,approach_nest,\n"
       "8.000,simbot_0,deposit,\n"
       "9.000,simbot_0,experiment_end,\n"
       "9.000,simbot_1,experiment_end,\n")
write("fuzz_events_csv", "log.csv", log.encode())
write("fuzz_events_csv", "quoted.csv",
      ("time_s,robot,event,detail\n0,a,experiment_start,\n"
       "1,\"a\",follow_beacon,\"green, \"\"the\"\" one\nnext,line\"\n2,a,experiment_end,\n").encode())
write("fuzz_events_csv", "crlf.csv", log.replace("\n", "\r\n").encode())

# The scene reader's input is a FuzzedDataProvider stream: a few arbitrary seeds.
for i, seed in enumerate([bytes(range(64)), bytes([255] * 48) + b"green,cyan",
                          bytes([1, 0, 3, 1, 7, 9] * 20)]):
    write("fuzz_scene_custom", "seed%d" % i, seed)
