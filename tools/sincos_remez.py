#!/usr/bin/env python3
"""Coefficients and error bounds for hatbox's sincos_2pi (src/fastmath/sincos_2pi.rs).

Run once: `python3 tools/sincos_remez.py > tools/sincos_remez.out` (needs mpmath); the Rust
constants in src/fastmath/coefficients.rs are pasted from its output.

After the exact reduction t = 4u - round(4u), t in [-1/2, 1/2], z = t^2 in [0, 1/4]:

    sin(pi/2 t) = t * P(z),   P ~ f(z) = sin(pi/2 sqrt z) / sqrt z          (f64)
    sin(pi/2 t) = t + t K(z), K ~ f(z) - 1, relative weight 1/f              (f32)
    cos(pi/2 t) = Q(z),       Q ~ F(z) = cos(pi/2 sqrt z),  Q(0) = 1 exactly

The f32 sin uses the split form because its last operation then adds the exact t to a
correction of a third of its size, so the rounding errors of the correction count a third:
the proven pre-rounding error drops from 1.81 uu (plain form, also printed) to 1.08 uu.

1. Remez exchange (linear, weighted) for the minimax coefficients, then rounding them to the
   target format one at a time, lowest degree first, re-optimising the rest after each
   rounding (so the final, representable coefficients are near-minimax).
2. A rigorous bound of |poly - function| for the rounded coefficients: the function is
   replaced by its Taylor polynomial T_N (alternating series, remainder <= first omitted
   term), and the polynomial D = poly - T_N is bounded on each of K cells of [0, 1/4] by
   |D(z_i)| + h |D'(z_i)| + h^2/2 max|D''| (the last from the coefficients' absolute values).
3. A rigorous bound of the rounding errors of the Horner evaluation in the target format
   (round to nearest, unit roundoff uu = 2^-24 or 2^-53), z itself computed as t*t, by the
   running bound E_k of |computed q_k - exact q_k| along Horner's rule, on each cell. Two
   evaluations: with separate multiplications and additions (two roundings a step), and
   with fused multiply-adds q_k = fl(c_k + z q_k+1) (one rounding a step), the form the
   f64 batch sampler uses (`sincos_quarter_turns_fused_f64`); both with the same
   coefficients.

All arithmetic here is mpmath at 60 significant digits, far below the bounds' margins.
"""
import struct
import sys
import mpmath as mp

mp.mp.dps = 60
B = mp.mpf(1) / 4  # z = t^2 in [0, 1/4]
HP = mp.pi / 2
K_CELLS = 8192
N_TAYLOR = 24


def f_sin(z):
    """f(z) = sin(pi/2 sqrt z)/sqrt z, so sin(pi/2 t) = t f(t^2)."""
    if z == 0:
        return HP
    s = mp.sqrt(z)
    return mp.sin(HP * s) / s


def f_cos(z):
    return mp.cos(HP * mp.sqrt(z))


def taylor(kind, n):
    if kind == "sinm1":
        T = taylor("sin", n)
        return [T[0] - 1] + T[1:]
    if kind == "sin":
        return [(-1) ** k * HP ** (2 * k + 1) / mp.factorial(2 * k + 1) for k in range(n + 1)]
    return [(-1) ** k * HP ** (2 * k) / mp.factorial(2 * k) for k in range(n + 1)]


def horner(c, z):
    acc = mp.mpf(0)
    for ck in reversed(c):
        acc = acc * z + ck
    return acc


def round_to(x, bits):
    """Round to nearest with a `bits`-bit significand (normal range)."""
    if x == 0:
        return mp.mpf(0)
    m, e = mp.frexp(x)
    return mp.ldexp(mp.nint(mp.ldexp(m, bits)), e - bits)


# ---------------------------------------------------------------- Remez

def make_err(kind, weight):
    func = {"sin": f_sin, "cos": f_cos, "sinm1": lambda z: f_sin(z) - 1}[kind]

    def W(z):
        if weight == "rel":
            return 1 / f_sin(z) if kind == "sinm1" else 1 / func(z)
        return mp.sqrt(z)  # absolute error of t * P(z)

    return func, W


def remez(kind, weight, coeffs, free, iters=40):
    """Minimax over [0, B] of W (poly - func), coefficients `free` free, others fixed."""
    func, W = make_err(kind, weight)
    fixed = [i for i in range(len(coeffs)) if i not in free]
    n = len(free)

    def err(c, z):
        return W(z) * (horner(c, z) - func(z))

    # pinned: the error at z = 0 is fixed and nonzero (free basis all vanish there)
    pinned = (0 not in free) and weight == "rel" and abs(err(coeffs, mp.mpf(0))) > 0
    npts = n + 1 - (1 if pinned else 0)
    # the free basis W z^j vanishes at z = 0 unless the constant is free and W(0) != 0
    open_at_0 = (0 not in free) or weight == "abs"
    if open_at_0:  # Chebyshev-like points in (0, B]
        X = [B / 2 * (1 - mp.cos(mp.pi * (i + 1) / npts)) for i in range(npts)]
    else:  # Chebyshev extrema on [0, B]
        X = [B / 2 * (1 - mp.cos(mp.pi * i / (npts - 1))) for i in range(npts)]
    c = list(coeffs)
    E = mp.mpf(0)
    for it in range(iters):
        ref = ([mp.mpf(0)] if pinned else []) + X
        A = mp.matrix(len(ref), n + 1)
        rhs = mp.matrix(len(ref), 1)
        for i, x in enumerate(ref):
            w = W(x)
            fixed_part = sum(c[j] * x ** j for j in fixed)
            for col, j in enumerate(free):
                A[i, col] = w * x ** j
            A[i, n] = -((-1) ** i)
            rhs[i] = w * (func(x) - fixed_part)
        sol = mp.lu_solve(A, rhs)
        for col, j in enumerate(free):
            c[j] = sol[col]
        E = sol[n]
        # locate extrema on a grid, refine, exchange
        G = 3000
        grid = [B * (1 - mp.cos(mp.pi * k / G)) / 2 for k in range(G + 1)]
        if open_at_0:
            grid = grid[1:]
        vals = [err(c, z) for z in grid]
        runs = []  # (z, value) of max |err| per constant-sign run
        start = 0
        for k in range(1, len(grid) + 1):
            if k == len(grid) or mp.sign(vals[k]) != mp.sign(vals[start]):
                j = max(range(start, k), key=lambda q: abs(vals[q]))
                a = grid[max(j - 1, 0)]
                b = grid[min(j + 1, len(grid) - 1)]
                zb = golden(lambda z: -abs(err(c, z)), a, b)
                if abs(err(c, zb)) < abs(vals[j]):
                    zb = grid[j]
                runs.append((zb, err(c, zb)))
                start = k
        if pinned:
            # the run containing 0+ has the sign of err(0); drop it from the free set when
            # its sign equals err(0)'s (0 represents it), keeping alternation after 0
            e0 = err(c, mp.mpf(0))
            if runs and mp.sign(runs[0][1]) == mp.sign(e0):
                runs = runs[1:]
        while len(runs) > npts:
            # pinned: the first kept run must alternate with err(0), so trim at the far end
            if not pinned and abs(runs[0][1]) < abs(runs[-1][1]):
                runs = runs[1:]
            else:
                runs = runs[:-1]
        if len(runs) < npts:
            raise RuntimeError(f"{kind}: only {len(runs)} alternations, need {npts}")
        newX = [r[0] for r in runs]
        mx = max(abs(r[1]) for r in runs)
        if pinned:
            mx = max(mx, abs(err(c, mp.mpf(0))))
        done = max(abs(a - b) for a, b in zip(newX, X)) < mp.mpf(10) ** -30
        X = newX
        print(f"    remez {kind} free={free} it={it}: |E| = {mp.nstr(abs(E), 8)}, max = {mp.nstr(mx, 8)}",
              file=sys.stderr)
        if done or (mx - abs(E)) / abs(E) < mp.mpf(10) ** -12:
            break
    return c, abs(E)


def golden(fn, a, b, it=80):
    g = (mp.sqrt(5) - 1) / 2
    x1, x2 = b - g * (b - a), a + g * (b - a)
    f1, f2 = fn(x1), fn(x2)
    for _ in range(it):
        if f1 < f2:  # maximise
            a, x1, f1 = x1, x2, f2
            x2 = a + g * (b - a)
            f2 = fn(x2)
        else:
            b, x2, f2 = x2, x1, f1
            x1 = b - g * (b - a)
            f1 = fn(x1)
    return (a + b) / 2


def fit(kind, weight, deg, bits, c0=None):
    """Minimax, then round coefficients one at a time (lowest first), refitting the rest."""
    coeffs = [mp.mpf(0)] * (deg + 1)
    free = list(range(deg + 1))
    if c0 is not None:
        coeffs[0] = mp.mpf(c0)
        free = free[1:]
    coeffs, E = remez(kind, weight, coeffs, free)
    E_unrounded = E
    while free:
        j = free.pop(0)
        coeffs[j] = round_to(coeffs[j], bits)
        if free:
            coeffs, E = remez(kind, weight, coeffs, free)
    return coeffs, E_unrounded


# ---------------------------------------------------------------- rigorous bounds

def poly_cells(kind, c):
    """Per cell i (z in [z_i, z_i+1]): upper bound of |P - func| and lower bound of func."""
    T = taylor(kind, N_TAYLOR)
    rem = abs(taylor(kind, N_TAYLOR + 1)[-1]) * B ** (N_TAYLOR + 1)
    d = [(c[k] if k < len(c) else 0) - T[k] for k in range(N_TAYLOR + 1)]
    dp = [k * d[k] for k in range(1, len(d))]
    M2 = sum(k * (k - 1) * abs(d[k]) * B ** (k - 2) for k in range(2, len(d)))
    h = B / K_CELLS
    out = []
    for i in range(K_CELLS):
        z0, z1 = h * i, h * (i + 1)
        dz = abs(horner(d, z0)) + h * abs(horner(dp, z0)) + h * h / 2 * M2
        # f and F decrease on [0, 1/4]; for sinm1 the weight is 1/f, f = 1 + T
        flow = horner(T, z1) - rem + (1 if kind == "sinm1" else 0)
        out.append((z0, z1, dz + rem, flow))
    return out


def lipschitz(c):
    return sum(k * abs(c[k]) * B ** (k - 1) for k in range(1, len(c)))


def horner_cells(c, uu, fused=False):
    """Per cell: (E0, M0, Pup) with E0 >= |Phat - P| (final add included), M0 >= |m - z q1|
    (the product before the final add), Pup >= |P| on the cell. z is computed as fl(t t).

    A step's product zhat qhat_k+1 differs from z q_k+1 by at most z (|q_k+1| + E_k+1) uu
    (z's rounding) + z E_k+1, plus its own rounding when not fused; the step's sum then adds
    its rounding, uu |q_k| with the error above inflated by (1 + uu)."""
    product_roundings = uu if fused else uu + uu * (1 + uu)
    n = len(c) - 1
    h = B / K_CELLS
    # partial polynomials q_k(z) = sum_{j>=k} c_j z^(j-k)
    qs = [c[k:] for k in range(n + 1)]
    L = [lipschitz(q) for q in qs]
    out = []
    for i in range(K_CELLS):
        z0, z1 = h * i, h * (i + 1)
        qup = [abs(horner(qs[k], z0)) + h * L[k] for k in range(n + 1)]
        E = mp.mpf(0)  # q_n = c_n exactly
        M = mp.mpf(0)
        for k in range(n - 1, -1, -1):
            M = z1 * ((qup[k + 1] + E) * product_roundings + E)
            E = M * (1 + uu) + uu * qup[k]
        out.append((E, M, qup[0]))
    return out


def bounds(kind, c, uu, mode, fused=False):
    P = poly_cells(kind, c)
    H = horner_cells(c, uu, fused)
    worst = mp.mpf(0)
    worst_poly = mp.mpf(0)
    for (z0, z1, perr, flow), (E, M, Pup) in zip(P, H):
        t1 = mp.sqrt(z1)
        if mode == "f32-sin":  # pre-rounding relative error of w = t * Phat
            b = (E + perr) / flow
            pe = perr / flow
        elif mode == "f32-sin-split":  # pre-rounding relative error of w = t + fl(t Khat)
            b = (uu * (Pup + E) + E + perr) / flow
            pe = perr / flow
        elif mode == "f32-cos":  # pre-rounding relative error of w = 1 + m
            b = (M + perr) / flow
            pe = perr / flow
        elif mode == "f64-sin":  # absolute error of fl(t * Phat)
            b = uu * t1 * (Pup + E) + t1 * (E + perr)
            pe = t1 * perr
        else:  # f64-cos, absolute error of the computed Q
            b = E + perr
            pe = perr
        worst = max(worst, b)
        worst_poly = max(worst_poly, pe)
    return worst_poly, worst


def show(name, c, bits):
    ty = "f32" if bits == 24 else "f64"
    for k, ck in enumerate(c):
        if bits == 24:
            hexbits = struct.unpack(">I", struct.pack(">f", float(ck)))[0]
            print(f"    {name}[{k}] = f32::from_bits(0x{hexbits:08x})  // {mp.nstr(ck, 12)}")
        else:
            hexbits = struct.unpack(">Q", struct.pack(">d", float(ck)))[0]
            print(f"    {name}[{k}] = f64::from_bits(0x{hexbits:016x})  // {mp.nstr(ck, 20)}")
    assert all(mp.mpf(float(ck)) == ck for ck in c), "coefficient not representable"


def main():
    U32 = mp.mpf(2) ** -24
    U64 = mp.mpf(2) ** -53
    print("# sincos_2pi coefficient fits (tools/sincos_remez.py)\n")
    plans = [
        # the plain form t * P(z); kept to show why f32 uses the split form below
        ("SIN_F32_PLAIN (comparison only, not used)", "sin", "rel", 3, 24, None, U32, "f32-sin"),
        # f32 sin as t + t * K(z), K ~ f - 1: the last operation adds the exact t
        ("SIN_F32 (K in sin = t + t K)", "sinm1", "rel", 3, 24, None, U32, "f32-sin-split"),
        ("COS_F32", "cos", "rel", 4, 24, 1, U32, "f32-cos"),
        ("SIN_F64", "sin", "abs", 6, 53, None, U64, "f64-sin"),
        ("COS_F64", "cos", "rel", 6, 53, 1, U64, "f64-cos"),
    ]
    for name, kind, weight, deg, bits, c0, uu, mode in plans:
        c, E = fit(kind, weight, deg, bits, c0)
        pe, tot = bounds(kind, c, uu, mode)
        print(f"## {name}: degree {deg} in z = t^2, {weight} weight")
        print(f"  minimax error before rounding the coefficients: {mp.nstr(E, 6)}")
        show(name.split(" ")[0], c, bits)
        unit = "relative" if mode.startswith("f32") else "absolute"
        print(f"  proven |poly - function| ({unit}, rounded coefficients): {mp.nstr(pe, 6)}"
              f" = {mp.nstr(pe / uu, 6)} uu")
        what = ("pre-final-rounding relative error rho" if mode.startswith("f32")
                else "total absolute error of the computed value")
        print(f"  proven {what}: {mp.nstr(tot, 6)} = {mp.nstr(tot / uu, 6)} uu"
              f" (uu = 2^-{24 if bits == 24 else 53})")
        if bits == 53:
            _, fused = bounds(kind, c, uu, mode, fused=True)
            print(f"  proven {what}, Horner by fused multiply-adds: {mp.nstr(fused, 6)}"
                  f" = {mp.nstr(fused / uu, 6)} uu")
        print()


if __name__ == "__main__":
    main()
