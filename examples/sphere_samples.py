#!/usr/bin/env python3
"""Uniform directions on the sphere by one of three methods, written as an N x 3 float32 .npy
by a program that is not hatbox (standard library only), for `hatbox compare`.

    python3 examples/sphere_samples.py METHOD N SEED OUT.npy

METHOD:
  gaussian     three normal deviates, normalized (Muller 1959)
  archimedes   z uniform in [-1, 1], phi uniform in [0, 2 pi) (the hat-box theorem)
  pole-bias    archimedes with v' = v^1.01 (a slight bias toward the south pole: a defect)
"""
import math
import random
import struct
import sys


def direction(method, rng):
    if method == "gaussian":
        while True:
            x, y, z = rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)
            r = math.sqrt(x * x + y * y + z * z)
            if r > 0:
                return x / r, y / r, z / r
    v = rng.random()
    if method == "pole-bias":
        v = v ** 1.01
    elif method != "archimedes":
        sys.exit(f"unknown method {method!r}: gaussian, archimedes or pole-bias")
    z = 2.0 * v - 1.0
    r = math.sqrt(max(0.0, (1.0 - z) * (1.0 + z)))
    phi = 2.0 * math.pi * rng.random()
    return r * math.cos(phi), r * math.sin(phi), z


def write_npy(path, rows):
    header = "{'descr': '<f4', 'fortran_order': False, 'shape': (%d, 3), }" % len(rows)
    # Magic, version 1.0, header length; the header padded with spaces to a multiple of 64.
    pad = 64 - (10 + len(header) + 1) % 64
    header = header + " " * pad + "\n"
    with open(path, "wb") as f:
        f.write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode("latin1"))
        for row in rows:
            f.write(struct.pack("<3f", *row))


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    method, n, seed, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    rng = random.Random(seed)
    write_npy(out, [direction(method, rng) for _ in range(n)])


if __name__ == "__main__":
    main()
