#!/usr/bin/env python3
"""Writes a uniform PNG on stdout, for the bad-input corpus (standard library only).

  make_png.py WIDTH HEIGHT [--bits 8|16] [--grey] [--value V] [--declare WxH]

--grey writes one channel (a depth image is 16-bit grey), else RGB. --declare writes WxH in the
IHDR header while the pixel data stays WIDTH x HEIGHT: a small file that claims to be huge (or
empty), which a decoder must refuse by its header before allocating anything.
"""
import argparse
import struct
import sys
import zlib


def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("width", type=int)
    parser.add_argument("height", type=int)
    parser.add_argument("--bits", type=int, choices=(8, 16), default=8)
    parser.add_argument("--grey", action="store_true")
    parser.add_argument("--value", type=int, default=128)
    parser.add_argument("--declare", default=None)
    args = parser.parse_args()
    channels = 1 if args.grey else 3
    sample = args.value.to_bytes(args.bits // 8, "big")
    row = b"\x00" + sample * (channels * args.width)  # filter type 0 per row
    pixels = zlib.compress(row * args.height, 9)
    width, height = (int(v) for v in args.declare.split("x")) if args.declare else (args.width, args.height)
    colour_type = 0 if args.grey else 2
    header = struct.pack(">IIBBBBB", width, height, args.bits, colour_type, 0, 0, 0)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", pixels) + chunk(b"IEND", b"")
    sys.stdout.buffer.write(png)


if __name__ == "__main__":
    main()
