#!/usr/bin/python3
"""Writes the seed corpus of the MikroKopter stream-decoder fuzz target (corpus_mikrokopter/).
An independent encoder of the frame format (not the C++ one) so the seeds also cross-check it."""
import os
import random
import struct


def encode(addr, cmd, payload):
    body = bytearray(b"#" + bytes([ord("a") + addr]) + cmd.encode())
    p = bytes(payload) + b"\0" * ((-len(payload)) % 3)
    for i in range(0, len(p), 3):
        a, b, c = p[i], p[i + 1], p[i + 2]
        for v in (a >> 2, ((a & 3) << 4) | (b >> 4), ((b & 15) << 2) | (c >> 6), c & 63):
            body.append(ord("=") + v)
    crc = sum(body) % 4096
    body += bytes([ord("=") + crc // 64, ord("=") + crc % 64, ord("\r")])
    return bytes(body)


def debug(tag):
    return encode(1, "D", struct.pack("<2B32h", 0, 0, tag, *range(31)))


out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus_mikrokopter")
os.makedirs(out, exist_ok=True)
rng = random.Random(1)
seeds = {
    "debug_frame": debug(100),
    "two_debug_frames": debug(1) + debug(2),
    "version_reply": encode(1, "V", bytes([0, 84, 11, 0, 2, 0, 0, 0, 0, 0])),
    "label_reply": encode(1, "A", bytes([5]) + b"Height Value    "),
    "confirm": encode(1, "B", bytes([7])),
    "extern_control": encode(1, "b", bytes([0, 0, 0, 6, 253, 0, 128, 0, 0, 0, 1])),
    "bad_crc": debug(3)[:-2] + b"==\r" + debug(4),
    "truncated": debug(5)[:40] + debug(6),
    "garbage_between": bytes(rng.randrange(256) for _ in range(50)).replace(b"#", b"x") + debug(7),
    "crlf": debug(8).replace(b"\r", b"\r\n") + debug(9),
    "oversize": b"#bD" + b"=" * 300 + b"\r" + debug(10),
    "empty_frame": b"#\r#b\r#bD\r" + debug(11),
}
for name, data in seeds.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(data)
print("wrote %d seeds to %s" % (len(seeds), out))
