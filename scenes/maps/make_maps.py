#!/usr/bin/env python3
"""Writes the composite surface maps of the sample scenes (docs/contact.md "Maps").

One RGB PNG per mapped surface (thesis sec. 6.4, fig. 6.7): red the height (times the
scene's `maps ... height H`), green the normal coefficient (0: a hole), blue the
tangential coefficient (it scales the surface's `friction`). Row 0 is the image's top.
Run once from this folder; the PNGs are committed. Standard library only.
"""
import struct
import zlib


def write_png(path, width, height, pixel):
    """pixel(x, y) -> (r, g, b), 0..255; 8-bit RGB, no interlace."""
    rows = bytearray()
    for y in range(height):
        rows.append(0)  # filter: none
        for x in range(width):
            rows.extend(pixel(x, y))

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(bytes(rows), 9)))
        f.write(chunk(b"IEND", b""))


SOLID = (0, 255, 255)       # no height, the surface's own restitution and friction
HOLE = (0, 0, 0)            # green 0: no surface
FRICTIONLESS = (0, 255, 0)  # blue 0: the friction cone scaled to nothing


def strainer(x, y):
    """64 x 64: a 4 x 4 lattice of round holes of radius 5 texels (fig. 6.7)."""
    cx, cy = 16 * (x // 16) + 7.5, 16 * (y // 16) + 7.5
    return HOLE if (x - cx) ** 2 + (y - cy) ** 2 <= 5 ** 2 else SOLID


FONT = {  # 5 x 7 capitals
    "T": ["#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."],
    "O": [".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."],
    "M": ["#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"],
    "A": [".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"],
}
WORD, SCALE, GAP, TOP = "TOMATO", 3, 3, 24  # font texel = 3 x 3 map texels
LETTERS_W, LETTERS_H = 108, 96


def letters(x, y):
    """108 x 96: the word TOMATO in full friction on a frictionless slope (sec. 6.4.2.2)."""
    width = len(WORD) * 5 * SCALE + (len(WORD) - 1) * GAP
    left = (LETTERS_W - width) // 2
    fx, fy = x - left, y - TOP
    if fx < 0 or fy < 0 or fy >= 7 * SCALE:
        return FRICTIONLESS
    letter, col = divmod(fx, 5 * SCALE + GAP)
    if letter >= len(WORD) or col >= 5 * SCALE:
        return FRICTIONLESS
    return SOLID if FONT[WORD[letter]][fy // SCALE][col // SCALE] == "#" else FRICTIONLESS


if __name__ == "__main__":
    write_png("strainer.png", 64, 64, strainer)
    write_png("letters.png", LETTERS_W, LETTERS_H, letters)
