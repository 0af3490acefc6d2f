#!/usr/bin/env python3
"""GGX (Trowbridge-Reitz) microfacet normals about +z, written by a program that is not hatbox.

Walter et al. 2007, eqs. 35-36: tan^2(theta) = alpha^2 xi / (1 - xi), phi = 2 pi xi'. The
normals have density D(h) cos(theta_h), what `hatbox check --expect ggx:ALPHA` tests.

    python3 examples/ggx_normals.py ALPHA N SEED [pdf | pdf-without-cos] > normals.txt

With a fourth argument, each line also holds the pdf the "sampler" reports: `pdf` writes the
right one, D cos(theta_h); `pdf-without-cos` writes D alone, a common bug.
"""
import math
import random
import sys


def main():
    alpha, n, seed = float(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
    report = sys.argv[4] if len(sys.argv) > 4 else None
    if report not in (None, "pdf", "pdf-without-cos"):
        sys.exit("the fourth argument is pdf or pdf-without-cos")
    rng = random.Random(seed)
    out = sys.stdout
    a2 = alpha * alpha
    for _ in range(n):
        xi, xi2 = rng.random(), rng.random()
        t2 = a2 * xi / (1.0 - xi)
        r = math.sqrt(1.0 + t2)
        sin_t, cos_t = math.sqrt(t2) / r, 1.0 / r
        phi = 2.0 * math.pi * xi2
        line = f"{sin_t * math.cos(phi):.17g} {sin_t * math.sin(phi):.17g} {cos_t:.17g}"
        if report is not None:
            q = 1.0 + (a2 - 1.0) * cos_t * cos_t
            d = a2 / (math.pi * q * q)
            line += f" {d * cos_t if report == 'pdf' else d:.17g}"
        out.write(line + "\n")


if __name__ == "__main__":
    main()
