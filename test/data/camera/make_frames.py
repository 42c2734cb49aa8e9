#!/usr/bin/python3
"""Writes the camera test footage: 8 frames of 320x240 8-bit PGM (image.0000.pgm ...), a dark
vertical pole on a lighter background drifting 2 px per frame, as the 100 Hz camera sees it at
about 1.2 m. The first 8 pixels of row 0 hold the frame index, so a test can tell frames apart.
Run from this directory; the output is committed (8 x 76.8 kB)."""

WIDTH, HEIGHT, FRAMES = 320, 240, 8
POLE_WIDTH_PX = 34  # 0.15 m seen at 1.2 m with fx = 270 px


def frame(k):
    centre = 150 + 2 * k
    rows = []
    for y in range(HEIGHT):
        row = bytearray(WIDTH)
        for x in range(WIDTH):
            background = 150 + (x * 60) // WIDTH  # a gentle horizontal gradient
            row[x] = 40 if abs(x - centre) <= POLE_WIDTH_PX // 2 else background
        if y == 0:
            row[0:8] = bytes([k] * 8)
        rows.append(bytes(row))
    return b"".join(rows)


for k in range(FRAMES):
    with open("image.%04d.pgm" % k, "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (WIDTH, HEIGHT))
        f.write(frame(k))
