#!/usr/bin/python3
"""Independent reference values for the single-scattering term of the sphere model
(issue #21; core/sphere/single_scattering.h, docs/single_scattering.md).

Run from the repository root with Debian's python3 and python3-mpmath:

    /usr/bin/python3 tests/data/make_single_scattering_reference.py

It writes tests/data/single_scattering_reference.csv (--no-write: print only).  Only
mpmath is used; nothing is shared with the C++.  The geometry is written with Cartesian
vectors, the Fresnel reflectance from the s and p amplitudes, the critical depths found
by a root finder on a scan (the C++ solves a quadratic), and the integrals by mp.quad.

Quantities, per unit power ENTERING the medium, sigma_s = sigma_s'/(1 - g),
sigma_t = sigma_s + sigma_a, Henyey-Greenstein phase p(mu) = (1 - g^2)/(4 pi (1 + g^2 -
2 g mu)^1.5):

  pencil   E(s) = int_0^{2R} sigma_s e^{-sigma_t t} p(w.v/d) e^{-sigma_t d}
                   (1 - F(mu_o)) mu_o / d^2 dt,
           the beam along w = (0, 0, -1) from the pole (0, 0, R), the scattering point
           x = (0, 0, R - t), the exit y = R (sin th, 0, cos th) at th = s/R, v = y - x,
           d = |v|, mu_o = v.y/(R d); F the reflectance of light inside going out (1
           beyond the critical angle).  radius 'inf': the half-space, y = (s, 0, 0),
           x = (0, 0, -t), outward normal +z, t to infinity.
  total    int E dA over the whole surface, computed instead from the scattering point's
           side: int_0^{2R} sigma_s e^{-sigma_t t} 2 pi int_{-1}^{1} p(-c) e^{-sigma_t l}
           (1 - F(mu)) dc dt, with c the direction's z-cosine, l the distance to the
           surface along it and mu its cosine to the normal there (the energy check: at
           sigma_a = 0 it is the fraction of the entering power scattered exactly once
           and escaping).

Columns: case,sigma_s,sigma_a,eta,g,radius_mm,quantity,distance_mm,value,est_rel_err.
est_rel_err: the change of the value when the working precision goes from 30 to 40
digits, or mpmath's own estimate if larger, relative to the value.
"""
import argparse
import datetime
import sys
import time

import mpmath as mp

CASES = [
    # name, sigma_s', sigma_a, eta, g, radius (mm or 'inf'), distances (mm)
    ("paper_R10", 1.0, 0.01, 1.3, 0.0, 10.0, [0.1, 0.5, 1.0, 3.0, 10.0, 25.0, 31.0]),
    ("paper_R5_g08", 1.0, 0.01, 1.3, 0.8, 5.0, [0.2, 1.0, 2.0, 6.0, 15.0]),
    ("paper_R100_g09", 1.0, 0.01, 1.3, 0.9, 100.0, [0.25, 0.5, 1.0, 2.0]),
    ("skin_blue_R10", 2.74, 0.21, 1.3, 0.0, 10.0, [0.1, 0.5, 2.0, 8.0]),
    ("eta_one_R10", 1.0, 0.01, 1.0, 0.0, 10.0, [0.2, 1.0, 5.0, 20.0]),
    ("eta_1_5_R2_g05", 0.5, 0.05, 1.5, 0.5, 2.0, [0.1, 0.7, 2.0, 5.0, 6.0]),
    ("halfspace", 1.0, 0.01, 1.3, 0.0, "inf", [0.1, 0.5, 1.0, 3.0]),
    ("halfspace_g08", 1.0, 0.01, 1.3, 0.8, "inf", [0.2, 1.0, 3.0]),
]
TOTAL_CASES = [
    ("paper_R10", 1.0, 0.01, 1.3, 0.0, 10.0),
    ("albedo_one_R5", 1.0, 0.0, 1.3, 0.0, 5.0),
    ("albedo_one_R5_g08", 1.0, 0.0, 1.3, 0.8, 5.0),
    ("albedo_one_R3_eta1", 1.0, 0.0, 1.0, 0.0, 3.0),
]


def fresnel_out(eta, mu):
    """Unpolarised reflectance for light inside (n_in/n_out = eta) at cosine mu."""
    mu = mp.mpf(mu)
    sin_t2 = eta * eta * (1 - mu * mu)
    if sin_t2 >= 1:
        return mp.mpf(1)
    ct = mp.sqrt(1 - sin_t2)
    # n1 = eta (inside), n2 = 1 (outside)
    rs = (eta * mu - ct) / (eta * mu + ct)
    rp = (mu - eta * ct) / (mu + eta * ct)
    return (rs * rs + rp * rp) / 2


def hg(g, mu):
    return (1 - g * g) / (4 * mp.pi * (1 + g * g - 2 * g * mu) ** mp.mpf(1.5))


def coefficients(sp, sa, g):
    ss = mp.mpf(sp) / (1 - mp.mpf(g))
    return ss, ss + mp.mpf(sa)


def pencil_geometry(radius, s):
    """Returns a function t -> (d, mu_o, mu_s) and the range of t."""
    if radius == "inf":
        y = mp.matrix([s, 0, 0])

        def geo(t):
            x = mp.matrix([0, 0, -t])
            v = y - x
            d = mp.norm(v)
            return d, v[2] / d, -v[2] / d
        return geo, mp.inf
    r = mp.mpf(radius)
    th = mp.mpf(s) / r
    y = mp.matrix([r * mp.sin(th), 0, r * mp.cos(th)])
    n = y / r

    def geo(t):
        x = mp.matrix([0, 0, r - t])
        v = y - x
        d = mp.norm(v)
        return d, (v[0] * n[0] + v[2] * n[2]) / d, -v[2] / d
    return geo, 2 * r


def critical_points(geo, t_end, eta, scale):
    """Depths where mu_o crosses the critical cosine, by a scan and a root finder."""
    if eta == 1:
        return []
    mu_c = mp.sqrt(1 - 1 / (mp.mpf(eta) ** 2))
    hi = t_end if t_end != mp.inf else 80 * scale
    n = 4000
    pts = [hi * mp.mpf(i) / n for i in range(1, n + 1)]
    f = lambda t: geo(t)[1] - mu_c
    roots = []
    prev_t, prev_f = pts[0], f(pts[0])
    for t in pts[1:]:
        ft = f(t)
        if (prev_f < 0) != (ft < 0):
            roots.append(mp.findroot(f, (prev_t, t), solver="anderson"))
        prev_t, prev_f = t, ft
    return roots


def pencil_value(sp, sa, eta, g, radius, s):
    eta = mp.mpf(eta)
    g = mp.mpf(g)
    sigma_s, sigma_t = coefficients(sp, sa, g)
    s = mp.mpf(s)
    geo, t_end = pencil_geometry(radius, s)

    def integrand(t):
        d, mu_o, mu_s = geo(t)
        if mu_o <= 0:
            return mp.mpf(0)
        tr = 1 - fresnel_out(eta, mu_o)
        if tr == 0:
            return mp.mpf(0)
        return sigma_s * mp.exp(-sigma_t * (t + d)) * hg(g, mu_s) * tr * mu_o / (d * d)

    scale = max(s, 1 / sigma_t)
    pts = [mp.mpf(0)] + critical_points(geo, t_end, eta, scale)
    # Subdivide geometrically about the exit's scale so that quad resolves the peak.
    k = s / 8
    while k < (t_end if t_end != mp.inf else 200 / sigma_t + 4 * s):
        pts.append(k)
        k *= 2
    pts.append(t_end if t_end != mp.inf else mp.inf)
    pts = sorted(set(p for p in pts if p >= 0 and (t_end == mp.inf or p <= t_end)))
    val, err = mp.quad(integrand, pts, error=True, maxdegree=10)
    return val, err


def total_value(sp, sa, eta, g, radius):
    eta = mp.mpf(eta)
    g = mp.mpf(g)
    sigma_s, sigma_t = coefficients(sp, sa, g)
    r = mp.mpf(radius)

    def inner(t):
        u = r - t  # the scattering point (0, 0, u)

        def over_c(c):
            # distance to the sphere along direction with z-cosine c (azimuth irrelevant)
            b = u * c
            l = -b + mp.sqrt(b * b - (u * u - r * r))
            mu = (u * c + l) / r
            tr = 1 - fresnel_out(eta, mu)
            return hg(g, -c) * mp.exp(-sigma_t * l) * tr
        # sin(exit angle) = |u| sin(direction's angle to the axis)/R (the chord's impact
        # parameter): total internal reflection for 1 - c^2 > (R/(u eta))^2, so the
        # integrand has kinks at c = +-sqrt(1 - (R/(u eta))^2), where quad is split.
        pts = [mp.mpf(-1), mp.mpf(1)]
        if eta > 1 and abs(u) * eta > r:
            cc = mp.sqrt(1 - (r / (u * eta)) ** 2)
            pts += [-cc, cc]
        pts += [mp.mpf(k) / 4 for k in range(-3, 4)]
        return 2 * mp.pi * mp.quad(over_c, sorted(set(pts)))

    # Total internal reflection starts to cut directions where |u| = R/eta: the inner
    # integral has a square-root onset in t there, so quad is split at those depths too.
    pts = [mp.mpf(0)] + [mp.mpf(2) ** k / sigma_t for k in range(-3, 8)] + [2 * r]
    if eta > 1:
        pts += [r - r / eta, r + r / eta]
    pts = sorted(set(p for p in pts if p <= 2 * r))
    val, err = mp.quad(lambda t: sigma_s * mp.exp(-sigma_t * t) * inner(t), pts, error=True)
    return val, err


def at_precision(dps, fn, *args):
    with mp.workdps(dps):
        v, e = fn(*args)
        return mp.mpf(v), mp.mpf(e)


def estimate(fn, *args, lo=30, hi=40):
    v30, e30 = at_precision(lo, fn, *args)
    v40, e40 = at_precision(hi, fn, *args)
    rel = max(abs(v40 - v30), e40) / abs(v40) if v40 != 0 else mp.mpf(0)
    return v40, rel


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args()
    start = time.time()
    rows = []
    for name, sp, sa, eta, g, radius, distances in CASES:
        for s in distances:
            v, rel = estimate(pencil_value, sp, sa, eta, g, radius, s)
            rows.append((name, sp, sa, eta, g, radius, "pencil", s, v, rel))
            print(name, s, mp.nstr(v, 17), mp.nstr(rel, 3), file=sys.stderr)
    for name, sp, sa, eta, g, radius in TOTAL_CASES:
        v, rel = estimate(total_value, sp, sa, eta, g, radius, lo=20, hi=25)
        rows.append((name, sp, sa, eta, g, radius, "total", 0.0, v, rel))
        print(name, "total", mp.nstr(v, 17), mp.nstr(rel, 3), file=sys.stderr)
    out = []
    out.append("# Single-scattering term of the sphere model: independent mpmath reference")
    out.append("# command: /usr/bin/python3 tests/data/make_single_scattering_reference.py")
    out.append(f"# mpmath {mp.__version__}, {datetime.date.today()}, {time.time() - start:.0f} s")
    out.append("case,sigma_s,sigma_a,eta,g,radius_mm,quantity,distance_mm,value,est_rel_err")
    for name, sp, sa, eta, g, radius, q, s, v, rel in rows:
        out.append(f"{name},{sp!r},{sa!r},{eta!r},{g!r},{radius},{q},{s!r},"
                   f"{mp.nstr(v, 20, min_fixed=1, max_fixed=0)},{mp.nstr(rel, 3)}")
    text = "\n".join(out) + "\n"
    if args.no_write:
        sys.stdout.write(text)
    else:
        with open("tests/data/single_scattering_reference.csv", "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
