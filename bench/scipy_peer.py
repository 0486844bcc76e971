#!/usr/bin/env python3
"""scipy peer: the `sss-explorer profile` computation as a researcher would write it in numpy.

What it computes (shared/PHYSICS.md; paper arXiv 1010.2623, reflectance per unit source power,
mm^-2): a point source at z0 = 1/sigma_t' under the entry point of a sphere of radius R0, zero
fluence on the extrapolated sphere R = R0 + zb, exitance -D dPsi/dr at r = R0 (PHYSICS.md section 3,
with the sign of the paper's printed series fixed):

    R(theta) = 1/(4 pi) [ (k + 1/d)(R0 - r' cos theta) e^{-k d}/d^2 + sum_m c_m P_m(cos theta) ],
    c_m = (2m+1) I_nu(k r') K_nu(kR)/I_nu(kR) d/dr[I_nu(k r)/sqrt r]_{r=R0} / sqrt r',  nu = m + 1/2,

beside the dipole on the sphere, eq. (5) at rho = s and eq. (5) at the chord (PHYSICS.md section 2).
The columns are sss-explorer's: distance_mm, exact, dipole, planar_dipole, chord_dipole.

How it is evaluated:
- c_m from the bounded ratios of PHYSICS.md section 5 (s_nu by backward recurrence, t_nu forward,
  the Wronskian for I_nu K_nu, I_nu(a)/I_nu(c) as a cumulative product). scipy.special.ive/kve are
  not usable here: at kR = 28 (R0 = 100 mm, Skin1 red) ive underflows to 0 and kve overflows to inf
  from nu ~ 400, while the series needs ~650 orders. The recurrences are O(M) Python loops over
  floats (a few ms at R0 = 100 mm, a small part of the compute); the O(N M) sum is numpy.
- Truncation as the program's: stop once the geometric bound on the tail, c_m r/(1 - r) with
  r = c_m/c_{m-1}, falls below 1e-16 of the peak R(0) (all c_m > 0, |P_m| <= 1).
- The Legendre series by the three-term recurrence over all orders, each order one vectorised
  step on the whole sample array, written in u = 1 - cos theta = 2 sin^2(theta/2) as a recurrence
  on P_m and D_m = P_m - P_{m-1} (D_{m+1} = m/(m+1) D_m - (2m+1)/(m+1) u P_m), so that small angles
  on large spheres keep their digits; likewise d^2 = z0^2 + 4 R0 r' sin^2(theta/2).

How the bench uses it: it is the baseline for the whole-process timing of `sss-explorer profile`.
After imports and one warm-up run it reports, as one JSON line, the median over --runs of compute
+ CSV (np.savetxt, '%.17g', into an io.StringIO), of the compute alone and of the CSV alone. With
--check PATH it also runs PATH profile with the same parameters and reports the largest relative
deviation of exact and dipole from the program's, over rows with exact_status ok and exact above
1e-12 of the peak, and the largest deviation of exact in units of the program's exact_error.
Agreement: far below the peak the series cancels (terms ~1e-3 of the peak summing to 1e-12 of
it), so any double-precision evaluation is good to ~1e-19 of the peak in absolute terms, not
relatively (PHYSICS.md section 5). Measured at R0 = 100 mm against this code run in long double:
peer and program both deviate ~1e-14 relative at 1e-5 of the peak, ~1e-10 at 1e-10, ~1e-8 at
1e-12 (where the program's own exact_error is 1e-3 relative). So max_rel_dev_exact reaches ~1e-7
at large radii by rounding on both sides, not disagreement; max_dev_exact_over_peak (~1e-16) and
max_dev_over_error (< 1) are the tests that hold on every row.
"""
import argparse
import io
import json
import math
import subprocess
import time

import numpy as np
import scipy  # for its version in the JSON: scipy.special is not on the path (see above)

TOLERANCE = 1e-16


def medium(sigma_s, sigma_a, eta):
    """k = sigma_tr, z0 and zb of PHYSICS.md section 1."""
    sigma_t = sigma_s + sigma_a
    D = 1.0 / (3.0 * sigma_t)
    fdr = -1.440 / eta**2 + 0.710 / eta + 0.668 + 0.0636 * eta
    A = (1.0 + fdr) / (1.0 - fdr)
    return math.sqrt(sigma_a / D), 1.0 / sigma_t, 2.0 * A * D


def dipole_term(z, k, r):
    """One source of eq. (5): z (k + 1/r) e^{-k r}/r^2."""
    return z * (k + 1.0 / r) * np.exp(-k * r) / r**2


def coefficients(k, r_src, R0, R):
    """c_m, m = 0..M-1, truncated by the tail rule, from the bounded Bessel ratios."""
    q = r_src * R0 / R**2  # c_m falls at least like q^m
    top = int(1.5 * math.log(TOLERANCE) / math.log(q)) + 40  # margin for factors polynomial in m
    x_src, x0, xR = k * r_src, k * R0, k * R
    # s_nu(x) = I_{nu+1}(x)/(x I_nu(x)), backward from an asymptotic seed 30 orders above `top`.
    xs2, x02, xR2 = x_src**2, x0**2, xR**2
    nu = top + 30.5
    a, b, c = (1.0 / (nu + math.sqrt(nu * nu + x2)) for x2 in (xs2, x02, xR2))
    backward = []
    for n in range(top + 30, -1, -1):
        if n <= top:
            backward.append((a, b, c))
        two_nu = 2.0 * n + 1.0
        a, b, c = 1.0 / (two_nu + xs2 * a), 1.0 / (two_nu + x02 * b), 1.0 / (two_nu + xR2 * c)
    s = np.array(backward[::-1]).T
    # t_nu(x) = x K_{nu+1}(x)/K_nu(x), forward from t_{1/2} = x + 1.
    forward = [xR + 1.0]
    for n in range(1, top + 1):
        forward.append(2.0 * n + 1.0 + xR2 / forward[-1])
    t = np.array(forward)

    def rho(ratio, s_a, x_a):  # I_nu(a)/I_nu(c), a = ratio * c, as a cumulative product
        if xR == 0.0:
            first = math.sqrt(ratio)
        else:
            first = (math.sqrt(1.0 / ratio) * math.exp(x_a - xR)
                     * math.expm1(-2.0 * x_a) / math.expm1(-2.0 * xR))
        steps = ratio * s_a[:-1] / s[2, :-1]
        return first * np.concatenate(([1.0], np.cumprod(steps)))

    m = np.arange(top + 1, dtype=float)
    ik = 1.0 / (t + xR2 * s[2])  # Wronskian: I_nu(x) K_nu(x)
    cm = ((2.0 * m + 1.0) / math.sqrt(r_src * R0) * rho(r_src / R, s[0], x_src)
          * rho(R0 / R, s[1], x0) * ik * (m / R0 + k * x0 * s[1]))
    peak = (k + 1.0 / (R0 - r_src)) * math.exp(-k * (R0 - r_src)) / (R0 - r_src) + np.cumsum(cm)
    with np.errstate(divide="ignore", invalid="ignore"):  # c_0 = 0 at sigma_a = 0; c_m may underflow
        r = cm[1:] / cm[:-1]
        done = np.flatnonzero((r < 1.0) & (cm[1:] * r / (1.0 - r) < TOLERANCE * peak[1:]))
    if done.size == 0:
        raise RuntimeError(f"series not converged within {top + 1} terms")
    return cm[:done[0] + 2]


def legendre_sum(cm, u):
    """sum_m c_m P_m(1 - u) by the recurrence on P_m and D_m = P_m - P_{m-1}."""
    p = np.ones_like(u)
    dp = -u  # D_1 = P_1 - P_0
    total = np.full_like(u, cm[0])
    tmp = np.empty_like(u)
    for n in range(1, cm.size):
        p += dp  # P_n
        total += cm[n] * p
        np.multiply(u, p, out=tmp)
        tmp *= (2.0 * n + 1.0) / (n + 1.0)
        dp *= n / (n + 1.0)
        dp -= tmp  # D_{n+1}
    return total


def profile(sigma_s, sigma_a, eta, R0, samples, max_distance):
    """The profile's columns as one (samples, 5) array, and the number of series terms."""
    k, z0, zb = medium(sigma_s, sigma_a, eta)
    r_src, R = R0 - z0, R0 + zb
    s = np.linspace(0.0, max_distance, samples)
    h = np.sin(s / (2.0 * R0))**2  # sin^2(theta/2)
    d = np.sqrt(z0**2 + 4.0 * R0 * r_src * h)
    free = (k + 1.0 / d) * (z0 + 2.0 * r_src * h) * np.exp(-k * d) / d**2
    cm = coefficients(k, r_src, R0, R)
    exact = (free + legendre_sum(cm, 2.0 * h)) / (4.0 * math.pi)
    zi = z0 + 2.0 * zb  # the image source, above the entry point
    r2 = np.sqrt(zi**2 + 4.0 * R0 * (R0 + zi) * h)
    dipole = (dipole_term(z0, k, d) + dipole_term(zi, k, r2)) / (4.0 * math.pi)

    def planar(rho):
        pair = dipole_term(z0, k, np.hypot(rho, z0)) + dipole_term(zi, k, np.hypot(rho, zi))
        return pair / (4.0 * math.pi)

    table = np.column_stack((s, exact, dipole, planar(s), planar(2.0 * R0 * np.sqrt(h))))
    return table, cm.size


def write_csv(table):
    out = io.StringIO()
    np.savetxt(out, table, fmt="%.17g", delimiter=",", comments="",
               header="distance_mm,exact,dipole,planar_dipole,chord_dipole")
    return out


def median_ms(runs, fn):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return 1e3 * float(np.median(times))


def check(program, args, table):
    """Largest deviations of exact and dipole from `program profile` with the same parameters."""
    cmd = [program, "profile", "--sigma-s", repr(args.sigma_s), "--sigma-a", repr(args.sigma_a),
           "--eta", repr(args.eta), "--radius", repr(args.radius), "--samples", str(args.samples),
           "--max-distance", repr(args.max_distance)]
    lines = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.splitlines()
    rows = [line.split(",") for line in lines if not line.startswith("#")]
    col = {name: i for i, name in enumerate(rows[0])}
    ref = np.array([[float(row[col[c]]) for c in ("distance_mm", "exact", "dipole", "exact_error")]
                    for row in rows[1:]])
    ok = np.array([row[col["exact_status"]] == "ok" for row in rows[1:]])
    keep = ok & (ref[:, 1] > 1e-12 * ref[:, 1].max())

    def rel(mine, theirs):
        return float(np.max(np.abs(mine[keep] / theirs[keep] - 1.0)))

    dev = np.abs(table[ok, 1] - ref[ok, 1])
    return {"rows_compared": int(keep.sum()),
            "max_distance_diff_mm": float(np.max(np.abs(table[:, 0] - ref[:, 0]))),
            "max_rel_dev_exact": rel(table[:, 1], ref[:, 1]),
            "max_rel_dev_dipole": rel(table[:, 2], ref[:, 2]),
            "max_dev_exact_over_peak": float(np.max(dev) / ref[:, 1].max()),
            "max_dev_over_error": float(np.max(dev / ref[ok, 3]))}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sigma-s", type=float, default=0.74, help="sigma_s', mm^-1 (Skin1 red)")
    parser.add_argument("--sigma-a", type=float, default=0.032, help="sigma_a, mm^-1 (Skin1 red)")
    parser.add_argument("--eta", type=float, default=1.3)
    parser.add_argument("--radius", type=float, default=10.0, help="R0, mm")
    parser.add_argument("--samples", type=int, default=1024)
    parser.add_argument("--max-distance", type=float, help="mm; default pi R0, the whole sphere")
    parser.add_argument("--runs", type=int, default=20)
    parser.add_argument("--check", metavar="PATH_TO_SSS_EXPLORER")
    args = parser.parse_args()
    z0 = 1.0 / (args.sigma_s + args.sigma_a)
    if not 1.01 * z0 <= args.radius <= 1e4:
        parser.error(f"--radius {args.radius} outside [1.01 z0, 1e4] mm, z0 = {z0} mm (as sss-explorer)")
    if args.max_distance is None:
        args.max_distance = math.pi * args.radius
    params = (args.sigma_s, args.sigma_a, args.eta, args.radius, args.samples, args.max_distance)

    table, terms = profile(*params)  # warm-up
    write_csv(table)
    result = {"samples": args.samples, "radius": args.radius, "terms": terms,
              "compute_ms": median_ms(args.runs, lambda: profile(*params)),
              "csv_ms": median_ms(args.runs, lambda: write_csv(table)),
              "total_ms": median_ms(args.runs, lambda: write_csv(profile(*params)[0])),
              "runs": args.runs, "numpy": np.__version__, "scipy": scipy.__version__}
    if args.check:
        result.update(check(args.check, args, table))
    print(json.dumps(result))


if __name__ == "__main__":
    main()
