#!/usr/bin/env python3
"""Cosine-weighted hemisphere directions with the pdf a sampler reports for each, written as
`x y z pdf` lines by a program that is not hatbox (standard library only), for `hatbox compare`
on two N x 4 files.

    python3 examples/cosine_pdfs.py PDF N SEED > OUT.txt

PDF (how the pdf column is computed; the directions depend on N and SEED only):
  exact        cos(theta) / pi
  polynomial   cos(theta) / pi in single precision (a port: relative differences ~1e-7)
  scaled       1.01 cos(theta) / pi (a pdf that is 1% too large: a defect)
"""
import math
import random
import struct
import sys


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    kind, n, seed = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    rng = random.Random(seed)
    out = sys.stdout
    for _ in range(n):
        u, v = rng.random(), rng.random()
        r, z, phi = math.sqrt(u), math.sqrt(1.0 - u), 2.0 * math.pi * v
        if kind == "exact":
            pdf = z / math.pi
        elif kind == "polynomial":
            pdf = f32(f32(z) * f32(1.0 / math.pi))
        elif kind == "scaled":
            pdf = 1.01 * z / math.pi
        else:
            sys.exit(f"unknown pdf {kind!r}: exact, polynomial or scaled")
        out.write(f"{r * math.cos(phi):.17g} {r * math.sin(phi):.17g} {z:.17g} {pdf:.17g}\n")


if __name__ == "__main__":
    main()
