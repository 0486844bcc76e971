#!/usr/bin/python3
"""Independent high-precision reference for the four exact-sphere models
(source x boundary) of issue #12, written to model_reference.csv.

Run from the repository root with Debian's python3 and python3-mpmath (mpmath only):

    time python3 tests/data/make_model_reference.py [--procs 2] [--no-write]

Geometry: pencil beam entering normally at the pole (theta = 0) of a sphere of
radius R0; value J(theta) = exitance at the surface point at geodesic distance
s = R0*theta, in mm^-2, per unit total source strength (the sources' own
strengths as defined below; alpha' times the value is exitance per unit power
entering).  Conventions (PHYSICS.md sections 1, 3, 8): st = sigma_s' + sigma_a,
D = 1/(3 st), k = sqrt(sigma_a/D), z0 = 1/st, A = (1+Fdr)/(1-Fdr), zb = 2AD,
G the Green's function of -D lap + sigma_a inside r < R0.

  point         unit source on the axis at r' = R0 - z0.
  beam          sources on the axis at depth t in [0, 2 R0] (signed height
                zeta = R0 - t), density st*exp(-st*t) dt; value = the integral
                of st e^{-st t} J_point-at-depth-t dt (not normalised).
  extrapolated  Phi = 0 on r = R = R0 + zb, J = -D dPhi/dr at R0.
  robin         Phi + zb dPhi/dr = 0 on r = R0, J = Phi/(2A).

Notation used below (nu = m + 1/2): for a source at signed height zeta on the
axis the order-m Legendre coefficient of the free field involves
hhat_m(zeta) = zeta^m sum_j c_mj zeta^(2j), c_mj = (k/2)^(2j)/(j! (m+3/2)_j),
an entire function of zeta (it is I_nu(k|zeta|)/sqrt|zeta| up to a constant, with
the sign (sgn zeta)^m of a source on the far side built in).  I_nu enters only
through this power series (checked against mp.besseli); K_nu only through the
ratio K_{nu+1}/K_nu by its forward recurrence (checked against mp.besselk at
spot orders and, with the power-series I_nu, by the Wronskian at every order).

How each model is computed
--------------------------
point/extrapolated (control; equals PHYSICS.md section 3):
    J = (1/4pi)[ free-space flux (closed form) + sum_m c_m P_m(cos theta) ],
    c_m = (2m+1) hhat_m(r') hhat_m'(R0) / (R hhat_m(R)^2 (p_R + q_R)),
    p_R = R hhat'/hhat, q_R = kR K_{nu+1}(kR)/K_nu(kR) - m (Wronskian form of
    K_nu/I_nu).  Geometric convergence (r'R0/R^2)^m; summed until the tail
    bound is < 1e-30 of the smallest value.  Checked against sphere_reference.csv.
    Half-space: the dipole of PHYSICS.md section 2.
point/robin: the total series (derived from the Wronskian g h' - g' h = 1/r^2)
    J = 1/(4 pi R0^2) sum_m (2m+1) [hhat_m(r')/hhat_m(R0)] / (1 + zb p_m/R0) P_m,
    p_m = R0 hhat_m'(R0)/hhat_m(R0); converges like (r'/R0)^m.  Cross-checked
    (asserted, every row) against the independent decomposition used for
    beam/robin below with a delta source.  Half-space:
    J = (1/(2 pi zb)) [ e^{-k r1}/r1 - (1/zb) int_0^inf e^{-u/zb} e^{-k r_u}/r_u du ]
    (image source + exponential image line), one mp.quad.
beam/extrapolated: as point/extrapolated with hhat_m(r') replaced by its depth
    integral H_m = sum_j c_mj M_{m+2j}, M_n = int_0^{2R0} st e^{-st t}(R0-t)^n dt
    in closed form (incomplete-gamma moments, all-positive series and stable
    backward recurrences), and the free-space flux integrated over depth with
    mp.quad (breakpoints graded about the nearest source).  Converges like
    (R0/R)^(2m).  sigma_a = 0: checked against the real-space Kelvin image
    (point image R^2/zeta of strength -R/|zeta|) integrated over depth.
    Half-space: mp.quad over depth of the planar dipole (real source at depth
    t, image at height t + 2 zb).
beam/robin (the hard one).  Per order, the robin field at R0 is the free field
    times T_m = eps (p+q)/(1 + eps p), eps = zb/R0, p = R0 h'/h, q = -R0 g'/g.
    Write T_m = 2 - U_m.  The "2" is twice the free field of the sources; U_m is
    (2 - eps)/(1 + eps m) exactly when k = 0, which is the Legendre coefficient
    of an image line: each source at zeta gets images at zeta*y, y in (0,1),
    with density (2-eps) c y^(c-1) dy, c = R0/zb (the sphere's form of the
    half-space's exponential image line).  So
      J = 1/(4 pi zb) [ int rho_net(zeta) e^{-kd}/d dzeta - sum_m r_m P_m ],
      rho_net = 2 st e^{-st(R0-zeta)} - n(zeta),  n = the images' density
      (closed-form series in zeta), and
      r_m = Ghat_m sum_j c_mj M_{m+2j} [ U_m - (2-eps)/(1 + eps(m+2j)) ],
    Ghat_m = (2m+1)/(R0 hhat_m(R0)(p+q)).  r_m = 0 identically when k = 0 (the
    value is then a single 1D quadrature).  For k > 0, r_m ~ m^-4; it is summed
    exactly to m = M (default 2000) and beyond M by an asymptotic model
    f_m = sum_p (A_p + (-1)^m B_p)/(m+1)^p, p = 4..9 (4..7 alternating),
    least-squares fitted on [M/3, M] (a second fit, p = 4..8 and 4..6 on
    [M/2, M], gauges it), whose full Legendre sums are exact 1D quadratures
      S_p(x) = sum_m P_m(x)/(m+1)^p = 1/Gamma(p) int_0^1 (-ln y)^(p-1)
               (1 - 2xy + y^2)^(-1/2) dy
    (p = 1 gives ln((1+sin(theta/2))/sin(theta/2)); checked).  The fit is
    validated against exact r_m at 2M and 4M.  The real-space integral is one
    mp.quad in zeta.  Half-space: J = (1/(2pi zb)) int_0^inf w(t) e^{-kr}/r dt with
    the net density w = st e^{-st t} - st (e^{-st t} - e^{-t/zb})/(1 - st zb)
    (the exponential image line folded into the beam), checked against the
    nested double integral.

Why independent of the C++: no order recurrences for I_nu (power series),
moments and image densities in closed form, the singular part of beam/robin
in real space by quadrature, the tail by exact Legendre sums of a fitted model;
nothing is taken from core/.

est_rel_err: the sum of (i) series tail bounds (geometric, or for beam/robin the
fit residual times a bound on sum_{m>M} |r_m||P_m|, plus the difference between
two different fits), (ii) quadrature errors estimated by recomputing every
integral with a different set of breakpoints (each interval halved) and taking
the difference, plus mp.quad's own estimates, (iii) 1e-30 for rounding
(mp.dps = 40, 45 where cancellation needs it), all relative to |value|.
"""

import argparse
import datetime
import math
import multiprocessing
import os
import sys
import time

import mpmath
from mpmath import mp, mpf

HERE = os.path.dirname(os.path.abspath(__file__))
DPS = 40
T_START = time.time()

# (name, sigma_s', sigma_a, eta): the float values of the strings are the inputs.
MATERIALS = [
    ("paper", "1", "0.01", "1.3"),
    ("skin1_red", "0.74", "0.032", "1.3"),
    ("marble_red", "2.19", "0.0021", "1.5"),
    ("no_absorption", "1", "0", "1.3"),
]
INF = float("inf")
RADII = {  # per model
    "point/extrapolated": [5.0, 10.0, INF],
    "point/robin": [5.0, 10.0, 20.0, INF],
    "beam/extrapolated": [5.0, 10.0, INF],
    "beam/robin": [5.0, 10.0, INF],
}
BASE_DISTANCES = [0.5, 1.0, 2.0, 4.0, 8.0]
HALFSPACE_EXTRA = [16.0]
M_EXACT = 2000   # beam/robin: exact orders before the fitted tail
# --diffusion grosjean (issue #21): D = (2 sigma_a + sigma_s')/(3 st^2) instead of 1/(3 st),
# everything else as above, for these media (where D differs: 1e-4 and 25 %), written to
# model_reference_grosjean.csv.
DIFFUSION = "classical"
# --exitance flux-fluence (issue #21): [HCJ13]'s ce J + cphi Phi with A from the same Fresnel
# moments, for the same media and radii as grosjean, written to model_reference_ff.csv.
EXITANCE = "flux"
GROSJEAN_MATERIALS = [
    ("paper", "1", "0.01", "1.3"),
    ("absorbing", "1", "0.5", "1.3"),
]
GROSJEAN_RADII = [5.0, 10.0, INF]


def log(msg):
    sys.stderr.write("[%7.1fs] %s\n" % (time.time() - T_START, msg))
    sys.stderr.flush()


def distances(model, radius):
    point = model.startswith("point")
    d = ([0.0] if point else []) + list(BASE_DISTANCES)
    if radius == INF:
        return d + HALFSPACE_EXTRA
    smax = math.pi * radius  # the double product, as the C++ validates it
    d = [x for x in d if x <= smax]
    d.append(smax - 1.0)
    if point:
        d.append(smax)
    return d


def fresnel_moments(eta):
    """C_i = int_0^1 R(mu) mu^i dmu, i = 1, 2, R the reflectance of light inside (1 beyond
    the critical angle), from the s and p amplitudes."""
    def refl(mu):
        st2 = eta**2 * (1 - mu**2)
        if st2 >= 1:
            return mpf(1)
        ct = mp.sqrt(1 - st2)
        rs = (eta * mu - ct) / (eta * mu + ct)
        rp = (mu - eta * ct) / (mu + eta * ct)
        return (rs**2 + rp**2) / 2
    muc = mp.sqrt(1 - 1 / eta**2) if eta > 1 else mpf(0)
    out = []
    for i in (1, 2):
        out.append(muc ** (i + 1) / (i + 1) + mp.quad(lambda mu: refl(mu) * mu**i, [muc, 1]))
    return out


class Medium:
    def __init__(self, ss, sa, eta):
        self.ss, self.sa, self.eta = mpf(ss), mpf(sa), mpf(eta)
        self.st = self.ss + self.sa
        if DIFFUSION == "grosjean":  # Grosjean's D (issue #21; [HCJ13]): k = sqrt(sigma_a/D)
            self.D = (2 * self.sa + self.ss) / (3 * self.st**2)
            self.k = mp.sqrt(self.sa / self.D)
        else:
            self.D = 1 / (3 * self.st)
            self.k = mp.sqrt(3 * self.sa * self.st)
        self.z0 = 1 / self.st
        e = self.eta
        # the decimal constants, exactly (as make_sphere_reference.py)
        fdr = -mpf("1.440") / e**2 + mpf("0.710") / e + mpf("0.668") + mpf("0.0636") * e
        self.A = (1 + fdr) / (1 - fdr)
        self.ce, self.cphi = mpf(1), mpf(0)  # exitance ce J + cphi Phi
        if EXITANCE == "flux-fluence":  # [HCJ13]: A and the exitance from the Fresnel moments
            c1, c2 = fresnel_moments(e)
            self.A = (1 + 3 * c2) / (1 - 2 * c1)
            self.ce, self.cphi = (1 - 3 * c2) / 2, (1 - 2 * c1) / 4
        self.zb = 2 * self.A * self.D


# ---------------------------------------------------------------- Bessel pieces

def hser(m, k, z):
    """(s0, s1): hhat_m(z) = z^m s0, z hhat_m'(z)/hhat_m(z) = m + s1/s0."""
    if k == 0:
        return mpf(1), mpf(0)
    y = (k * z / 2) ** 2
    t = mpf(1)
    s0, s1 = mpf(1), mpf(0)
    j = 0
    tiny = mpf(10) ** (-mp.dps - 3)
    while True:
        j += 1
        t = t * y / (j * (m + mpf(0.5) + j))
        s0 += t
        s1 += 2 * j * t
        if t < tiny * s0:
            return s0, s1


def hcoef(m, k, z):
    """[c_mj z^(2j)] for j = 0.. (terms of s0)."""
    if k == 0:
        return [mpf(1)]
    y = (k * z / 2) ** 2
    out = [mpf(1)]
    j = 0
    tiny = mpf(10) ** (-mp.dps - 3)
    while True:
        j += 1
        out.append(out[-1] * y / (j * (m + mpf(0.5) + j)))
        if out[-1] < tiny * out[0]:
            return out


def k_ratios(x, n):
    """rho[m] = K_{m+3/2}(x)/K_{m+1/2}(x), m = 0..n-1 (forward recurrence, stable for K)."""
    rho = [1 + 1 / x]
    for m in range(1, n):
        rho.append(1 / rho[-1] + (2 * m + 1) / x)
    return rho


def check_bessel(k, z, rho, orders):
    """Asserts the power series against mp.besseli and the K ratios against mp.besselk."""
    if k == 0:
        return
    x = k * z
    for m in orders:
        if m >= len(rho):
            continue
        nu = m + mpf(0.5)
        s0, s1 = hser(m, k, z)
        with mp.workdps(80):
            i0 = mp.besseli(nu, x)
            i1 = mp.besseli(nu + 1, x)
            k0 = mp.besselk(nu, x)
            k1 = mp.besselk(nu + 1, x)
        iv = (x / 2) ** nu * s0 / mp.gamma(nu + 1)
        assert abs(iv / i0 - 1) < mpf(10) ** -34, ("I series", m)
        assert abs((m + s1 / s0) / (m + x * i1 / i0) - 1) < mpf(10) ** -34, ("I ratio", m)
        assert abs(rho[m] / (k1 / k0) - 1) < mpf(10) ** -32, ("K ratio", m)
        # Wronskian I_nu K_{nu+1} + I_{nu+1} K_nu = 1/x with K_{nu+1} = rho K_nu
        w = k0 * (i0 * rho[m] + i1) * x
        assert abs(w - 1) < mpf(10) ** -32, ("Wronskian", m)


# ---------------------------------------------------------------- depth moments

def moments(st, R0, n_max):
    """mu_n = M_n / R0^n, M_n = int_0^{2R0} st e^{-st t} (R0 - t)^n dt, n = 0..n_max.
    M_n = st R0^(n+1) e^{-a} [E+_n(a) + (-1)^n E-_n(a)], a = st R0, E+-_n = int_0^1 e^{+-av} v^n dv,
    both by backward recurrence from an all-positive series at the top."""
    a = st * R0
    with mp.workdps(mp.dps + int(float(a) / 2.3) + 15):
        ea, ema = mp.exp(a), mp.exp(-a)

        def eplus(n):  # sum_i a^i/(i! (n+i+1)), all positive
            s, term, i = mpf(0), mpf(1), 0
            while True:
                t = term / (n + i + 1)
                s += t
                if i > a and t < s * mpf(10) ** (-mp.dps):
                    return s
                i += 1
                term *= a / i

        def eminus(n):  # e^{-a} sum_i a^i n!/(n+i+1)!, all positive
            s, t, i = mpf(0), 1 / mpf(n + 1), 0
            while True:
                s += t
                if t < s * mpf(10) ** (-mp.dps):
                    return s * ema
                i += 1
                t *= a / (n + i + 1)

        top = n_max + 40
        ep, em = [None] * (top + 1), [None] * (top + 1)
        ep[top], em[top] = eplus(top), eminus(top)
        for n in range(top, 0, -1):
            ep[n - 1] = (ea - a * ep[n]) / n
            em[n - 1] = (ema + a * em[n]) / n
        # checks: closed forms at n = 0 and the direct series in the middle
        assert abs(ep[0] / ((ea - 1) / a) - 1) < mpf(10) ** -36
        assert abs(em[0] / ((1 - ema) / a) - 1) < mpf(10) ** -36
        for n in (1, n_max // 3, n_max):
            assert abs(ep[n] / eplus(n) - 1) < mpf(10) ** -36
            assert abs(em[n] / eminus(n) - 1) < mpf(10) ** -36
        mu = [st * R0 * ema * (ep[n] + (em[n] if n % 2 == 0 else -em[n])) for n in range(n_max + 1)]
    return [+x for x in mu]


# ---------------------------------------------------------------- quadrature

def graded_points(lo, hi, centre, width, extra=()):
    pts = {lo, hi}
    for p in extra:
        if lo < p < hi:
            pts.add(p)
    if lo < centre < hi:
        pts.add(centre)
    if width > 0:
        for f in (0.25, 1, 3, 10, 30, 100):
            for p in (centre - f * width, centre + f * width):
                if lo < p < hi:
                    pts.add(p)
    return sorted(pts)


def quad2(f, pts):
    """(value, error estimate): tanh-sinh on pts, then again with every interval halved."""
    v1, e1 = mp.quad(f, pts, error=True)
    fine = []
    for a, b in zip(pts[:-1], pts[1:]):
        fine.append(a)
        if mp.isinf(b):
            continue
        fine.append((a + b) / 2)
    fine.append(pts[-1])
    v2, e2 = mp.quad(f, fine, error=True)
    return v2, abs(v2 - v1) + abs(e1) + abs(e2)


def legendre_sums(coefs_list, x):
    """[sum_m c[m] P_m(x) for c in coefs_list] (upward recurrence)."""
    n = max(len(c) for c in coefs_list)
    sums = [mpf(0)] * len(coefs_list)
    p0, p1 = mpf(1), x
    for m in range(n):
        pm = p0 if m == 0 else p1
        for i, c in enumerate(coefs_list):
            if m < len(c):
                sums[i] += c[m] * pm
        if m >= 1:
            p0, p1 = p1, ((2 * m + 1) * x * p1 - m * p0) / (m + 1)
    return sums


# ---------------------------------------------------------------- geometry

class Sphere:
    def __init__(self, med, R0):
        self.med, self.R0 = med, mpf(R0)
        self.R = self.R0 + med.zb
        self.eps = med.zb / self.R0
        self.c = self.R0 / med.zb

    def kernel(self, zeta, theta_cos):
        """e^{-kd}/d, d the distance from the surface point to the axis point zeta."""
        d = mp.sqrt(self.R0**2 + zeta**2 - 2 * self.R0 * zeta * theta_cos)
        return mp.exp(-self.med.k * d) / d

    def flux_kernel(self, zeta, ct):
        """-d/dr (e^{-kd}/d) at r = R0."""
        R0, k = self.R0, self.med.k
        d = mp.sqrt(R0**2 + zeta**2 - 2 * R0 * zeta * ct)
        return (k + 1 / d) * (R0 - zeta * ct) * mp.exp(-k * d) / d**2

    def beam_weight(self, zeta):
        st = self.med.st
        return st * mp.exp(-st * (self.R0 - zeta))

    def zeta_points(self, theta, extra=()):
        R0 = self.R0
        return graded_points(-R0, R0, R0 * mp.cos(theta), R0 * abs(mp.sin(theta)), extra)


# ---------------------------------------------------------------- point/extrapolated & beam/extrapolated

def extrapolated_coefficients(sph, source_h, nmax, fluence=False):
    """c_m, m < nmax, of the correction series for the extrapolated boundary; source_h(m) is the
    source's hhat_m (point) or its depth integral (beam), divided by R0^m.  fluence: the
    coefficients f_m of 4 pi D Phi(R0) = kernel - sum f_m P_m instead (hhat_m(R0) in place
    of its derivative)."""
    med, R0, R = sph.med, sph.R0, sph.R
    k = med.k
    coefs = []
    rho = k_ratios(k * R, nmax + 2) if k > 0 else None
    if k > 0:
        check_bessel(k, R, rho, [0, 1, 7, 40, min(150, nmax)])
    for m in range(nmax):
        s0R0, s1R0 = hser(m, k, R0)
        s0R, s1R = hser(m, k, R)
        if k > 0:
            pq = (m + s1R / s0R) + (k * R * rho[m] - m)
        else:
            pq = mpf(2 * m + 1)
        radial = s0R0 * R0 if fluence else (m * s0R0 + s1R0)
        cm = (2 * m + 1) * source_h(m) * (R0 / R) ** (2 * m) * radial / (R0 * R * s0R**2 * pq)
        coefs.append(cm)
    return coefs


def point_extrapolated(med, R0, dists):
    rows = []
    if R0 == INF:
        z0, zb, k = med.z0, med.zb, med.k
        for s in dists:
            rho = mpf(s)
            r1 = mp.sqrt(rho**2 + z0**2)
            r2 = mp.sqrt(rho**2 + (z0 + 2 * zb) ** 2)
            v = (z0 * (k + 1 / r1) * mp.exp(-k * r1) / r1**2
                 + (z0 + 2 * zb) * (k + 1 / r2) * mp.exp(-k * r2) / r2**2) / (4 * mp.pi)
            phi = (mp.exp(-k * r1) / r1 - mp.exp(-k * r2) / r2) / (4 * mp.pi * med.D)
            rows.append((s, med.ce * v + med.cphi * phi, mpf(10) ** -30))
        return rows
    sph = Sphere(med, R0)
    rp = sph.R0 - med.z0
    q = rp * sph.R0 / sph.R**2
    nmax = int(math.log(1e-34) / math.log(float(q))) + 60
    source = lambda m: (rp / sph.R0) ** m * hser(m, med.k, rp)[0]
    coefs = extrapolated_coefficients(sph, source, nmax)
    assert all(c > 0 for c in coefs[1:])
    qt = tail_ratio(coefs)
    ff = med.cphi != 0
    fcoefs = extrapolated_coefficients(sph, source, nmax, fluence=True) if ff else None
    for s in dists:
        th = mpf(s) / sph.R0
        ct = mp.cos(th)
        free = sph.flux_kernel(rp, ct)
        ser = legendre_sums([coefs], ct)[0]
        v = (free + ser) / (4 * mp.pi)
        tail = 2 * coefs[-1] * qt / (1 - qt)  # |P_m| <= 1, geometric tail, factor 2 spare
        err = tail / (4 * mp.pi) / abs(v)
        if ff:  # + cphi Phi(R0); the fluence's f_m fall faster than the c_m
            phi = (sph.kernel(rp, ct) - legendre_sums([fcoefs], ct)[0]) / (4 * mp.pi * med.D)
            v = med.ce * v + med.cphi * phi
            err = (med.ce + med.cphi / med.D) * tail / (4 * mp.pi) / abs(v)
        rows.append((s, v, err + mpf(10) ** -30))
    return rows


def beam_extrapolated(med, R0, dists):
    rows = []
    st, zb, k = med.st, med.zb, med.k
    if R0 == INF:
        for s in dists:
            rho = mpf(s)

            def f(t):
                r1 = mp.sqrt(rho**2 + t**2)
                r2 = mp.sqrt(rho**2 + (t + 2 * zb) ** 2)
                flux = (t * (k + 1 / r1) * mp.exp(-k * r1) / r1**2
                        + (t + 2 * zb) * (k + 1 / r2) * mp.exp(-k * r2) / r2**2)
                fluence = (mp.exp(-k * r1) / r1 - mp.exp(-k * r2) / r2) / med.D
                return st * mp.exp(-st * t) * (med.ce * flux + med.cphi * fluence)
            pts = graded_points(mpf(0), mpf(60) / st + 4 * rho, mpf(0), rho, [1 / st, 5 / st, 20 / st]) + [mp.inf]
            pts = sorted(set(pts))
            v, e = quad2(f, pts)
            rows.append((s, v / (4 * mp.pi), e / abs(v) + mpf(10) ** -30))
        return rows
    sph = Sphere(med, R0)
    q = (sph.R0 / sph.R) ** 2
    nmax = int(math.log(1e-34) / math.log(float(q))) + 60
    mu = moments(st, sph.R0, nmax + 80)

    def H(m):
        cj = hcoef(m, k, sph.R0)
        return sum(c * mu[m + 2 * j] for j, c in enumerate(cj))
    coefs = extrapolated_coefficients(sph, H, nmax)
    assert all(c > 0 for c in coefs[1:])
    qt = tail_ratio(coefs)
    ff = med.cphi != 0
    fcoefs = extrapolated_coefficients(sph, H, nmax, fluence=True) if ff else None
    # spot check of H_m against direct quadrature of the depth integral
    for m in (0, 3, 40):
        def hd(zeta, m=m):
            s0, _ = hser(m, k, abs(zeta))
            return sph.beam_weight(zeta) * zeta**m * s0
        direct = mp.quad(hd, [-sph.R0, 0, sph.R0 - 1, sph.R0]) / sph.R0**m
        assert abs(direct / H(m) - 1) < mpf(10) ** -25, ("H_m", m)
    kworst = mpf(0)
    for s in dists:
        th = mpf(s) / sph.R0
        ct = mp.cos(th)
        free, e_free = quad2(lambda z: sph.beam_weight(z) * sph.flux_kernel(z, ct), sph.zeta_points(th, [0]))
        ser = legendre_sums([coefs], ct)[0]
        v = (free + ser) / (4 * mp.pi)
        tail = 2 * coefs[-1] * qt / (1 - qt)
        err = (tail + e_free) / (4 * mp.pi) / abs(v) + mpf(10) ** -30
        if ff:  # + cphi Phi(R0): the fluence's free term over depth and its series
            ffree, e_ffree = quad2(lambda z: sph.beam_weight(z) * sph.kernel(z, ct), sph.zeta_points(th, [0]))
            phi = (ffree - legendre_sums([fcoefs], ct)[0]) / (4 * mp.pi * med.D)
            flux_v = v
            v = med.ce * flux_v + med.cphi * phi
            err = ((med.ce + med.cphi / med.D) * tail + med.ce * e_free
                   + med.cphi / med.D * e_ffree) / (4 * mp.pi) / abs(v) + mpf(10) ** -30
        if k == 0:
            # independent: the Kelvin image (point image at R^2/zeta, strength -R/zeta) in real space
            R = sph.R

            def kel(z):
                zi = R**2 / z
                di = mp.sqrt(sph.R0**2 + zi**2 - 2 * sph.R0 * zi * ct)
                d = mp.sqrt(sph.R0**2 + z**2 - 2 * sph.R0 * z * ct)
                return sph.beam_weight(z) * ((sph.R0 - z * ct) / d**3 - (R / abs(z)) * (sph.R0 - zi * ct) / di**3)
            kv, ke = quad2(kel, sph.zeta_points(th, [0]))
            kv /= 4 * mp.pi
            fv = flux_v if ff else v
            assert abs(kv / fv - 1) < mpf(10) ** -20 + err, ("Kelvin beam", s, kv, fv)
            kworst = max(kworst, abs(kv / fv - 1))
        rows.append((s, v, err))
    log("  beam/extrapolated R0=%g %s: %d terms%s" % (float(sph.R0), med_name(med), nmax,
        ", Kelvin real-space image vs series %.1e" % float(kworst) if k == 0 else ""))
    return rows


# ---------------------------------------------------------------- robin

def robin_coefficient_parts(sph, m, s0R0, s1R0, rho_m):
    """(pref, U, p): pref = Ghat_m R0^m = (2m+1)/(R0 s0(R0) (p+q)) (Wronskian form of
    (2m+1) g_m(R0) over the normalisation of hhat), U_m = (2 + eps(p-q))/(1 + eps p), p = R0 h'/h."""
    k, eps = sph.med.k, sph.eps
    p = m + s1R0 / s0R0
    q = (k * sph.R0 * rho_m - m) if k > 0 else mpf(m + 1)
    pref = (2 * m + 1) / (sph.R0 * s0R0 * (p + q))
    U = (2 + eps * (p - q)) / (1 + eps * p)
    return pref, U, p


def image_density_point(sph, rp):
    eps, c = sph.eps, sph.c
    return lambda zeta: (2 - eps) * c * (zeta / rp) ** (c - 1) / rp


def image_density_beam(sph):
    """n(zeta): the images (zeta*y, density (2-eps) c y^(c-1) dy) of the beam's sources."""
    med, R0, eps, c = sph.med, sph.R0, sph.eps, sph.c
    st = med.st
    a = st * R0
    pref = (2 - eps) * c * st * mp.exp(-a)
    extra = int(2 * float(a) / 2.3) + 8

    # Q_s(x) = x^(c-1) int_x^R0 e^{s st w} w^-c dw  (s = +-1)
    #        = sum_i [ (s a)^i X - (s st x)^i ] / (i! (i + 1 - c)),  X = (x/R0)^(c-1)
    #        = X C_s - F_s(x),  C_s = sum_i (s a)^i/(i!(i+1-c)),  F_s(x) = sum_i (s st x)^i/(i!(i+1-c)).
    # (Termwise: x^(c-1) (R0^(w) - x^(w))/w with w = i+1-c.)  The cancellation X C_s - F_s as
    # x -> R0 costs absolute accuracy ~ 10^-dps C_s only, and the alternating sums for s < 0 get
    # extra digits.  Needs c away from the integers (asserted); the cases have |i+1-c| >= 0.08.
    assert min(abs(i + 1 - c) for i in range(int(float(c)) + 3)) > mpf("1e-3"), ("c near an integer", c)
    work = {1: mp.dps + 5, -1: mp.dps + extra}

    def series(y, sign):
        with mp.workdps(work[sign]):
            y = +y
            s, term, i, big = mpf(0), mpf(1), 0, mpf(0)
            while True:
                t = term / (i + 1 - c)
                s += t
                big = max(big, abs(t))
                if i > y + 10 and abs(t) < big * mpf(10) ** (-mp.dps):
                    return s
                i += 1
                term *= sign * y / i
    C = {1: series(a, 1), -1: series(a, -1)}
    # F_s(st x) in fixed point (Python integers, P fractional bits; the same sum, ~100x faster
    # than mpf arithmetic); checked against the mpf series below.
    P = int(work[-1] * 3.33) + 64
    nterms = int(3 * float(a)) + 140
    inv = [(1 << (2 * P)) // int(mp.nint(mp.ldexp(i + 1 - c, P))) for i in range(nterms)]

    def series_fixed(y, sign):
        Y = int(mp.nint(mp.ldexp(y, P)))
        if sign < 0:
            Y = -Y
        t = 1 << P
        acc = 0
        i = 0
        while True:
            acc += (t * inv[i]) >> P
            i += 1
            t = (t * Y >> P) // i
            if t == 0 or i >= nterms:
                assert i < nterms, "series_fixed: too few terms"
                return mp.ldexp(mpf(acc), -P)

    for y in (mpf("0.001"), a / 3, a):
        for sg in (1, -1):
            assert abs(series_fixed(y, sg) / series(y, sg) - 1) < mpf(10) ** (-mp.dps + 2), ("fixed", y, sg, series_fixed(y, sg) - series(y, sg))

    def Q(x, sign):
        with mp.workdps(work[sign]):
            X = mp.exp((c - 1) * mp.log(x / R0))
            return +(X * C[sign] - series_fixed(st * x, sign))

    def n(zeta):
        if zeta > 0:
            return pref * Q(zeta, 1)
        return pref * Q(-zeta, -1)
    return n


def robin_remainder_coefs(sph, source_mu, mlist, rho):
    """r_m (see the header) for the orders in mlist; source_mu(n) = M_n/R0^n (beam) or
    (r'/R0)^n (point source)."""
    med, R0, eps = sph.med, sph.R0, sph.eps
    k = med.k
    out = []
    for m in mlist:
        s0, s1 = hser(m, k, R0)
        pref, U, _ = robin_coefficient_parts(sph, m, s0, s1, rho[m] if rho else None)
        cj = hcoef(m, k, R0)
        acc = mpf(0)
        for j, cc in enumerate(cj):
            acc += cc * source_mu(m + 2 * j) * (U - (2 - eps) / (1 + eps * (m + 2 * j)))
        out.append(pref * acc)
    return out


def S_p(p, x, half_angle_sin2):
    """sum_m P_m(x)/(m+1)^p = 1/Gamma(p) int_0^1 (-ln y)^(p-1) (1 - 2xy + y^2)^(-1/2) dy,
    with 1 - x = 2 half_angle_sin2 given separately (no cancellation)."""
    g = mp.sqrt(half_angle_sin2)
    f = lambda y: (-mp.log(y)) ** (p - 1) / mp.sqrt((1 - y) ** 2 + 4 * y * half_angle_sin2)
    pts = [mpf(0)]
    for fac in (64, 16, 4, 1):
        if 0 < 1 - fac * g < 1:
            pts.append(1 - fac * g)
    pts.append(mpf(1))
    v, e = quad2(f, pts)
    return v / mp.factorial(p - 1), e / mp.factorial(p - 1)


def check_S1():
    """S_1(cos theta) = ln((1 + sin(theta/2))/sin(theta/2)), and S_p against direct sums."""
    for th in (mpf("0.05"), mpf(1), mpf(3)):
        h = mp.sin(th / 2)
        v, _ = S_p(1, mp.cos(th), h**2)
        assert abs(v / mp.log((1 + h) / h) - 1) < mpf(10) ** -30, ("S_1", th)
    th = mpf("0.7")
    x = mp.cos(th)
    v, _ = S_p(4, x, mp.sin(th / 2) ** 2)
    n = 3000
    coefs = [1 / mpf(m + 1) ** 4 for m in range(n)]
    direct = legendre_sums([coefs], x)[0]
    bound = 2 * mpf(n) ** -3.5 / 3.5 * mp.sqrt(2 / (mp.pi * mp.sin(th)))
    assert abs(v - direct) < bound, ("S_4", v, direct)


def fit_tail(r, M, lo, n_smooth, n_alt):
    """Least squares of (m+1)^4 r_m over m in [lo, M] on powers of u = 1/(m+1), smooth and
    alternating.  Returns (A, B): r_m ~ sum_i (A_i + (-1)^m B_i)/(m+1)^(4+i)."""
    cols = n_smooth + n_alt
    K = 2 * max(n_smooth, n_alt)
    pw = [mpf(0)] * K        # sum u^k
    pw_alt = [mpf(0)] * K    # sum (-1)^m u^k
    b = [mpf(0)] * K         # sum u^k y_m
    b_alt = [mpf(0)] * K     # sum (-1)^m u^k y_m
    for m in range(lo, M + 1):
        u = 1 / mpf(m + 1)
        y = r[m] * (m + 1) ** 4
        sg = 1 if m % 2 == 0 else -1
        uk = mpf(1)
        for kk in range(K):
            pw[kk] += uk
            b[kk] += uk * y
            if sg > 0:
                pw_alt[kk] += uk
                b_alt[kk] += uk * y
            else:
                pw_alt[kk] -= uk
                b_alt[kk] -= uk * y
            uk *= u
    ATA = mp.zeros(cols, cols)
    ATb = mp.zeros(cols, 1)
    for i in range(cols):
        ai, si = (i, False) if i < n_smooth else (i - n_smooth, True)
        ATb[i] = b_alt[ai] if si else b[ai]
        for j in range(cols):
            aj, sj = (j, False) if j < n_smooth else (j - n_smooth, True)
            ATA[i, j] = pw_alt[ai + aj] if si != sj else pw[ai + aj]
    with mp.workdps(2 * mp.dps):
        sol = mp.lu_solve(ATA, ATb)
    return [sol[i] for i in range(n_smooth)], [sol[n_smooth + i] for i in range(n_alt)]


def fit_eval(A, B, m):
    """The fitted model f_m = sum_i (A_i + (-1)^m B_i)/(m+1)^(4+i)."""
    u = 1 / mpf(m + 1)
    sg = 1 if m % 2 == 0 else -1
    return (sum(a * u ** (4 + i) for i, a in enumerate(A))
            + sg * sum(b * u ** (4 + i) for i, b in enumerate(B)))


def tail_ratio(coefs, last=20):
    """Largest ratio c_{m+1}/c_m over the last terms (asserted < 1): the geometric tail's ratio."""
    q = max(coefs[m + 1] / coefs[m] for m in range(len(coefs) - last - 1, len(coefs) - 1))
    assert 0 < q < 1, q
    return q


def point_robin(med, R0, dists):
    rows = []
    k, zb, z0 = med.k, med.zb, med.z0
    if R0 == INF:
        for s in dists:
            rho = mpf(s)
            r1 = mp.sqrt(rho**2 + z0**2)
            f = lambda u: mp.exp(-u / zb) * mp.exp(-k * mp.sqrt(rho**2 + (z0 + u) ** 2)) / mp.sqrt(rho**2 + (z0 + u) ** 2)
            pts = sorted(set(graded_points(mpf(0), 60 * zb + 4 * rho, mpf(0), rho + z0, [zb, 5 * zb]) + [mp.inf]))
            I, e = quad2(f, pts)
            v = (mp.exp(-k * r1) / r1 - I / zb) / (2 * mp.pi * zb)
            rows.append((s, v, e / zb / (2 * mp.pi * zb) / abs(v) + mpf(10) ** -30))
        # flux: int J 2 pi rho d rho = e^{-k z0}/(1 + zb k) (Fourier transform at 0)
        return rows
    sph = Sphere(med, R0)
    R0m = sph.R0
    rp = R0m - z0
    x = rp / R0m
    nmax = int(math.log(1e-36) / math.log(float(x))) + 80
    rho = k_ratios(k * R0m, nmax + 2) if k > 0 else None
    if k > 0:
        check_bessel(k, R0m, rho, [0, 1, 9, 60, 400])
    total = []
    for m in range(nmax):
        s0, s1 = hser(m, k, R0m)
        s0p, _ = hser(m, k, rp)
        p = m + s1 / s0
        total.append((2 * m + 1) * x**m * (s0p / s0) / (1 + sph.eps * p) / (4 * mp.pi * R0m**2))
    qt = tail_ratio(total)
    # decomposition (as for beam/robin) with a delta source: remainder coefficients
    rem = robin_remainder_coefs(sph, lambda n: x**n, range(nmax), rho)
    nimg = image_density_point(sph, rp)
    worst = mpf(0)
    for s in dists:
        th = mpf(s) / R0m
        ct = mp.cos(th)
        v = legendre_sums([total], ct)[0]
        tail = 2 * total[-1] * qt / (1 - qt)
        # decomposition
        I, e = quad2(lambda z: nimg(z) * sph.kernel(z, ct),
                     graded_points(mpf(0), rp, R0m * ct, R0m * abs(mp.sin(th))))
        vr = legendre_sums([rem], ct)[0]
        v2 = (2 * sph.kernel(rp, ct) - I - vr) / (4 * mp.pi * zb)
        err = tail / abs(v) + mpf(10) ** -30
        assert abs(v2 / v - 1) < mpf(10) ** -20 + err + e / abs(v), ("point/robin decomposition", s, v, v2)
        worst = max(worst, abs(v2 / v - 1))
        rows.append((s, v, err))
    log("  point/robin R0=%g %s: %d terms, total series vs decomposition: %.1e"
        % (float(R0m), med_name(med), nmax, float(worst)))
    return rows


def beam_robin(med, R0, dists, M=None):
    M = M or M_EXACT
    rows = []
    k, zb, st = med.k, med.zb, med.st
    if R0 == INF:
        # net density: st e^{-st t} - st (e^{-st t} - e^{-t/zb})/(1 - st zb)
        delta = (1 - st * zb) / zb

        def w(t):
            # (e^{-st t} - e^{-t/zb})/(1 - st zb) = -e^{-st t} expm1(-t delta)/(zb delta)
            if delta != 0:
                img = -mp.exp(-st * t) * mp.expm1(-t * delta) / (zb * delta)
            else:
                img = mp.exp(-st * t) * t / zb
            return st * mp.exp(-st * t) - st * img
        for s in dists:
            rho = mpf(s)
            f = lambda t: w(t) * mp.exp(-k * mp.sqrt(rho**2 + t**2)) / mp.sqrt(rho**2 + t**2)
            pts = sorted(set(graded_points(mpf(0), 60 * (zb + 1 / st) + 4 * rho, mpf(0), rho,
                                           [zb, 1 / st, 5 * zb, 5 / st]) + [mp.inf]))
            v, e = quad2(f, pts)
            v /= 2 * mp.pi * zb
            e /= 2 * mp.pi * zb
            if s == 1.0 and med_name(med) == "paper":
                # the nested double integral, unfolded (one row: it is slow)
                def inner(t):
                    g = lambda u: mp.exp(-u / zb) * mp.exp(-k * mp.sqrt(rho**2 + (t + u) ** 2)) / mp.sqrt(rho**2 + (t + u) ** 2)
                    return mp.quad(g, [0, zb, 10 * zb, mp.inf]) / zb
                with mp.workdps(20):
                    g2 = mp.quad(lambda t: st * mp.exp(-st * t) * (mp.exp(-k * mp.sqrt(rho**2 + t**2)) / mp.sqrt(rho**2 + t**2) - inner(t)),
                                 [0, rho, 1 / st, 10 / st, mp.inf]) / (2 * mp.pi * zb)
                assert abs(g2 / v - 1) < mpf(10) ** -12, ("beam/robin half-space nested", g2, v)
                log("  beam/robin half-space %s s=1: folded vs nested double integral %.1e"
                    % (med_name(med), float(abs(g2 / v - 1))))
            rows.append((s, v, e / abs(v) + mpf(10) ** -30))
        return rows

    sph = Sphere(med, R0)
    R0m, eps = sph.R0, sph.eps
    if k > 0:
        mcheck = [2 * M, 4 * M]
        mu = moments(st, R0m, 4 * M + 120)
        rho = k_ratios(k * R0m, 4 * M + 2)
        check_bessel(k, R0m, rho, [0, 1, 13, 200, M])
        t0 = time.time()
        r = robin_remainder_coefs(sph, lambda n: mu[n], range(M + 1), rho)
        rcheck = robin_remainder_coefs(sph, lambda n: mu[n], mcheck, rho)
        # the fit used (6 smooth + 4 alternating powers on [M/3, M]) and a second one that
        # gauges it (5 + 3 on [M/2, M]); residual: in the fit range and at 2M, 4M (exact r_m)
        fits = [fit_tail(r, M, M // 3, 6, 4), fit_tail(r, M, M // 2, 5, 3)]
        A0, B0 = fits[0]
        scale = abs(A0[0]) + abs(B0[0])   # |r_m| <~ scale/(m+1)^4
        resid = max([abs(fit_eval(A0, B0, m) - rr) * (m + 1) ** 4 / scale for m, rr in zip(mcheck, rcheck)]
                    + [abs(fit_eval(A0, B0, m) - r[m]) * (m + 1) ** 4 / scale for m in range(M // 2, M + 1, 7)])
        log("  beam/robin R0=%g %s: (M+1)^4 r_M = %s, fit residual %.1e (%.0f s)"
            % (float(R0m), med_name(med), mp.nstr(r[M] * (M + 1) ** 4, 8), float(resid), time.time() - t0))
        assert resid < mpf(10) ** -6, ("fit residual", resid)
        nbasis = max(len(A0), len(B0), len(fits[1][0]), len(fits[1][1]))
        inv = [[1 / mpf(m + 1) ** (4 + i) for m in range(M + 1)] for i in range(nbasis)]
    else:
        mu = moments(st, R0m, 10)
    nimg = image_density_beam(sph)
    # checks of the image density's moments: int n zeta^N dzeta = (2-eps) M_N/(1 + eps N)
    for N in (0, 3):
        mom = mp.quad(lambda z: nimg(z) * z**N, [-R0m, 0, R0m])
        assert abs(mom / ((2 - eps) * mu[N] * R0m**N / (1 + eps * N)) - 1) < mpf(10) ** -25, ("image moments", N)

    def rho_net(z):
        return 2 * sph.beam_weight(z) - nimg(z)
    for s in dists:
        th = mpf(s) / R0m
        ct = mp.cos(th)
        I, e = quad2(lambda z: rho_net(z) * sph.kernel(z, ct), sph.zeta_points(th, [0]))
        rem, erem = mpf(0), mpf(0)
        if k > 0:
            sin2 = mp.sin(th / 2) ** 2
            cos2 = mp.cos(th / 2) ** 2
            P = [mpf(1), ct]
            for m in range(1, M):
                P.append(((2 * m + 1) * ct * P[m] - m * P[m - 1]) / (m + 1))
            sr = mp.fsum(r[m] * P[m] for m in range(M + 1))
            part = [mp.fsum(inv[i][m] * P[m] for m in range(M + 1)) for i in range(nbasis)]
            part_alt = [mp.fsum((inv[i][m] if m % 2 == 0 else -inv[i][m]) * P[m] for m in range(M + 1))
                        for i in range(nbasis)]
            full = [S_p(4 + i, ct, sin2) for i in range(nbasis)]
            full_alt = [S_p(4 + i, -ct, cos2) for i in range(nbasis)]
            tails = []
            for A, B in fits:
                t = mp.fsum(A[i] * (full[i][0] - part[i]) for i in range(len(A))) \
                    + mp.fsum(B[i] * (full_alt[i][0] - part_alt[i]) for i in range(len(B)))
                et = mp.fsum(abs(A[i]) * full[i][1] for i in range(len(A))) \
                    + mp.fsum(abs(B[i]) * full_alt[i][1] for i in range(len(B)))
                tails.append((t, et))
            rem = sr + tails[0][0]
            # sum_{m>M} |P_m|/(m+1)^4 <= min(M^-3/3, sqrt(2/(pi sin theta)) M^-3.5/3.5) (Bernstein)
            sn = abs(mp.sin(th))
            pbound = mpf(M) ** -3 / 3
            if sn > 0:
                pbound = min(pbound, mp.sqrt(2 / (mp.pi * sn)) * mpf(M) ** -3.5 / 3.5)
            erem = abs(tails[1][0] - tails[0][0]) + tails[0][1] + 10 * resid * scale * pbound
        v = (I - rem) / (4 * mp.pi * zb)
        err = (e + erem) / (4 * mp.pi * zb) / abs(v) + mpf(10) ** -30
        rows.append((s, v, err))
    return rows


MED_NAMES = {}


def med_name(med):
    return MED_NAMES.get(id(med), "?")


# ---------------------------------------------------------------- jobs

def run_job(job):
    model, mat, R0 = job
    mp.dps = DPS
    name, ss, sa, eta = mat
    med = Medium(float(ss), float(sa), float(eta))
    MED_NAMES[id(med)] = name
    dists = distances(model, R0)
    t0 = time.time()
    if model == "point/extrapolated":
        rows = point_extrapolated(med, R0, dists)
    elif model == "point/robin":
        rows = point_robin(med, R0, dists)
    elif model == "beam/extrapolated":
        rows = beam_extrapolated(med, R0, dists)
    else:
        rows = beam_robin(med, R0, dists)
    for s, v, e in rows:
        assert v > 0, (model, name, R0, s, v)
    log("%s %s R0=%g: %d rows, max est_rel_err %.1e (%.0f s)"
        % (model, name, R0, len(rows), max(float(e) for _, _, e in rows), time.time() - t0))
    out = []
    for s, v, e in rows:
        out.append((model, name, float(ss), float(sa), float(eta), R0, s, mp.nstr(v, 25, min_fixed=1, max_fixed=0), float(e)))
    return out


def global_checks():
    """Checks that do not belong to one job."""
    mp.dps = DPS
    check_S1()
    # point/extrapolated against sphere_reference.csv (paper_R10, skin1_red)
    path = os.path.join(HERE, "sphere_reference.csv")
    want = {}
    with open(path) as f:
        for line in f:
            if line.startswith("#") or line.startswith("case,"):
                continue
            c = line.strip().split(",")
            if c[0] in ("paper_R10", "skin1_red"):
                want.setdefault(c[0], []).append((float(c[1]), float(c[2]), float(c[3]), float(c[4]), float(c[5]), mpf(c[6])))
    n = 0
    for case, items in want.items():
        ss, sa, eta, R0 = items[0][:4]
        med = Medium(ss, sa, eta)
        ds = [it[4] for it in items]
        got = point_extrapolated(med, R0, ds)
        for (s, v, e), it in zip(got, items):
            assert abs(v / it[5] - 1) < mpf(10) ** -25, ("sphere_reference", case, s, v, it[5])
            n += 1
    # half-space point/robin: flux int J 2 pi rho d rho = e^{-k z0}/(1 + zb k) (the Fourier
    # transform at 0); sigma_a = 0: 1, with the tail beyond rho_c from J ~ (z0 + zb)/(2 pi rho^3)
    for ss, sa in (("1", "0"), ("0.74", "0.032")):
        med = Medium(float(ss), float(sa), 1.3)
        k, zb, z0 = med.k, med.zb, med.z0
        with mp.workdps(18):
            def J(rho):
                r1 = mp.sqrt(rho**2 + z0**2)
                I = mp.quad(lambda u: mp.exp(-u / zb) * mp.exp(-k * mp.sqrt(rho**2 + (z0 + u) ** 2)) / mp.sqrt(rho**2 + (z0 + u) ** 2),
                            [0, zb, 10 * zb, 50 * zb, mp.inf])
                return (mp.exp(-k * r1) / r1 - I / zb) / (2 * mp.pi * zb)
            if k == 0:
                rc = mpf(1000)
                flux = mp.quad(lambda rho: 2 * mp.pi * rho * J(rho), [0, 0.5, 2, 8, 32, 128, 512, rc]) + (z0 + zb) / rc
            else:
                flux = mp.quad(lambda rho: 2 * mp.pi * rho * J(rho), [0, 0.5, 2, 8, 32, 128, 512, mp.inf])
            want_f = mp.exp(-k * z0) / (1 + zb * k)
            assert abs(flux / want_f - 1) < mpf(10) ** -7, ("half-space robin flux", ss, sa, flux, want_f)
    log("global checks passed (%d sphere_reference rows, S_p sums, half-space robin flux)" % n)


def main():
    global M_EXACT, DPS
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--procs", type=int, default=2)
    ap.add_argument("--no-write", action="store_true")
    ap.add_argument("--models", default="")
    ap.add_argument("--materials", default="")
    ap.add_argument("--m-exact", type=int, default=M_EXACT,
                    help="beam/robin: exact orders before the fitted tail (validation: vary it)")
    ap.add_argument("--dps", type=int, default=DPS, help="working precision (validation: raise it)")
    ap.add_argument("--diffusion", choices=("classical", "grosjean"), default="classical")
    ap.add_argument("--exitance", choices=("flux", "flux-fluence"), default="flux")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    global DIFFUSION, EXITANCE
    DIFFUSION, EXITANCE = args.diffusion, args.exitance
    ff = EXITANCE == "flux-fluence"
    if ff and DIFFUSION != "classical":
        ap.error("--exitance flux-fluence with the classical D only")
    grosjean = DIFFUSION == "grosjean" or ff  # the same media and radii, no global checks
    if args.out is None:
        args.out = os.path.join(HERE, "model_reference_ff.csv" if ff else
                                "model_reference_grosjean.csv" if grosjean else "model_reference.csv")
    M_EXACT, DPS = args.m_exact, args.dps
    mp.dps = DPS
    jobs = []
    for model in ("beam/robin", "point/robin", "beam/extrapolated", "point/extrapolated"):
        if args.models and model not in args.models.split(","):
            continue
        for mat in (GROSJEAN_MATERIALS if grosjean else MATERIALS):
            if args.materials and mat[0] not in args.materials.split(","):
                continue
            for R0 in (GROSJEAN_RADII if grosjean else RADII[model]):
                jobs.append((model, mat, R0))
    with multiprocessing.Pool(args.procs) as pool:
        # The global checks are of the classical D (sphere_reference.csv is the paper's).
        checks = None if grosjean else pool.apply_async(global_checks)
        results = pool.map(run_job, jobs, chunksize=1)
        if checks:
            checks.get()
    rows = [r for res in results for r in res]
    elapsed = time.time() - T_START
    if not args.no_write:
        path = args.out
        with open(path, "w") as f:
            f.write("# Exact-sphere model reference (issue #12): pencil beam entering normally at the pole.\n")
            if DIFFUSION == "grosjean":
                f.write("# Diffusion coefficient: Grosjean's, D = (2 sigma_a + sigma_s')/(3 sigma_t'^2) (issue #21).\n")
            if ff:
                f.write("# Exitance: flux and fluence, (1 - 3C2)/2 J + (1 - 2C1)/4 Phi, A = (1 + 3C2)/(1 - 2C1) (issue #21).\n")
            f.write("# Generated by: python3 tests/data/make_model_reference.py%s   (from the repository root)\n"
                    % (" --exitance flux-fluence" if ff else " --diffusion grosjean" if grosjean else ""))
            f.write("# mpmath %s (backend %s), Python %s, date %s, run time %.0f s, mp.dps %d\n"
                    % (mpmath.__version__, mpmath.libmp.BACKEND, sys.version.split()[0],
                       datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M UTC"), elapsed, DPS))
            f.write("# value: exitance J in 1/mm^2 per unit total source strength at geodesic distance\n")
            f.write("# distance_mm from the entry point (radius_mm inf: half-space, distance = rho).\n")
            f.write("# Models and methods: see the script's header and tests/data/README.md.\n")
            f.write("model,sigma_s,sigma_a,eta,radius_mm,distance_mm,value,est_rel_err\n")
            for model, name, ss, sa, eta, R0, s, v, e in rows:
                f.write("%s,%r,%r,%r,%s,%r,%s,%.2e\n" % (model, ss, sa, eta, "inf" if R0 == INF else repr(R0), s, v, e))
        log("wrote %s (%d rows)" % (path, len(rows)))
    # summary
    print("%-20s %5s %14s %14s" % ("model", "rows", "min est_err", "max est_err"))
    for model in ("point/extrapolated", "point/robin", "beam/extrapolated", "beam/robin"):
        es = [r[8] for r in rows if r[0] == model]
        if es:
            print("%-20s %5d %14.2e %14.2e" % (model, len(es), min(es), max(es)))
    print("total %d rows in %.0f s" % (len(rows), elapsed))


if __name__ == "__main__":
    main()
