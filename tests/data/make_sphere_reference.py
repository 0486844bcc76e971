#!/usr/bin/python3
"""Independent high-precision reference generator for the diffusion (dipole /
extrapolated-boundary) reflectance of a sphere.

Run with Debian's python and python3-mpmath (tested with mpmath 1.2.1):

    /usr/bin/python3 tests/data/make_sphere_reference.py

It writes, next to this script:
    sphere_reference.csv        profile values (exact series, dipole on sphere, planar dipole)
    sphere_reference_peaks.csv  case,peak  (max of the exact profile over the case's distances)
    sphere_flux_reference.csv   case,flux  (closed-form total flux)

See README.md in this directory for the conventions.  Everything is computed
with mpmath; the modified Bessel functions come from direct mp.besseli /
mp.besselk evaluations at every order (no ratio recurrences).

Why the precision is large in places: at large polar angles the exact value is
exponentially small (~exp(-2 k R0)) while the Legendre series terms are O(1),
so the series has to be summed with (and its coefficients known to) absolute
accuracy ~1e-30 * |R|.  The script estimates the needed precision per
distance, sums, and then checks rigorous-style error bounds (truncation tail,
coefficient rounding, recurrence rounding).  Distances whose series would need
more than --max-terms terms are not computed: their 'exact' is written as nan
and exact_digits as 0 (this only happens for paper_R10000 at large distances,
where the value is < 1e-230 and needs millions of terms).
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

# name, sigma_s', sigma_a, eta, R0  (decimal strings; the float value of the
# string is the input, used exactly via mpf(float))
CASES = [
    ("paper_R10", "1", "0.01", "1.3", "10"),
    ("paper_R100", "1", "0.01", "1.3", "100"),
    ("paper_R1000", "1", "0.01", "1.3", "1000"),
    ("paper_R10000", "1", "0.01", "1.3", "10000"),
    ("sigma_a_zero_R10", "1", "0", "1.3", "10"),
    ("sigma_a_zero_R10000", "1", "0", "1.3", "10000"),
    ("sigma_a_tiny_R10", "1", "1e-9", "1.3", "10"),
    ("sigma_a_tiny_R1000", "1", "1e-9", "1.3", "1000"),
    ("high_absorption", "0.5", "5", "1.3", "10"),
    ("low_albedo_extreme", "0.01", "10", "1.3", "1"),
    ("far_side", "1", "1", "1.3", "100"),
    ("far_side_underflow", "2", "10", "1.3", "20"),
    ("barely_larger", "0.99", "0.01", "1.3", "1.01"),
    ("eta_one", "1", "0.01", "1.0", "10"),
    ("eta_two", "1", "0.01", "2.0", "10"),
    ("low_scattering", "0.01", "0", "1.3", "200"),
    ("skin1_red", "0.74", "0.032", "1.3", "10"),
]

Z0_FACTORS = [0.01, 0.1, 0.3, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 3000]
PI_FACTORS = [0.1, 0.25, 0.5, 0.75, 0.9, 0.99]

MIN_DPS = 45          # never work below this (outputs carry 30 digits)
STOP_REL = mpf(10) ** -40   # series stopping tolerance (tail bound / |running sum|)
EXTRA_TERMS = 300     # keep summing at least this many terms past the stop point
OUT_DIGITS = 30

LN10 = math.log(10.0)


def log(msg):
    sys.stderr.write("[%7.1fs] %s\n" % (time.time() - T_START, msg))
    sys.stderr.flush()


T_START = time.time()


# --------------------------------------------------------------------------
# Parameters
# --------------------------------------------------------------------------

def case_floats(case):
    name, ss, sa, eta, r0 = case
    return float(ss), float(sa), float(eta), float(r0)


class Params(object):
    """Derived quantities, computed at the current mp precision from the exact
    binary values of the float inputs."""

    def __init__(self, floats):
        ss, sa, eta, r0 = [mpf(v) for v in floats]
        self.ss, self.sa, self.eta, self.R0 = ss, sa, eta, r0
        st = ss + sa
        self.st = st
        self.D = 1 / (3 * st)
        self.k = mp.sqrt(3 * sa * st)
        self.z0 = 1 / st
        self.Fdr = (-mpf("1.440") / eta ** 2 + mpf("0.710") / eta + mpf("0.668")
                    + mpf("0.0636") * eta)
        self.A = (1 + self.Fdr) / (1 - self.Fdr)
        self.zb = 2 * self.A * self.D
        self.R = r0 + self.zb          # extrapolated radius
        self.rp = r0 - self.z0         # source radius r'
        self.xs = self.k * self.rp
        self.x0 = self.k * r0
        self.xR = self.k * self.R


def distances(floats):
    ss, sa, eta, r0 = floats
    z0 = 1.0 / (ss + sa)
    lim = 0.99 * math.pi * r0
    ds = {0.0}
    for f in Z0_FACTORS:
        v = float("%.6g" % (z0 * f))
        if v < lim:
            ds.add(v)
    for f in PI_FACTORS:
        ds.add(float("%.6g" % (math.pi * r0 * f)))
    ds.add(math.pi * r0)
    return sorted(ds)


# --------------------------------------------------------------------------
# Bessel pieces (direct mpmath evaluations)
# --------------------------------------------------------------------------

def eta_u(z):
    """Debye exponent: I_nu(nu z) ~ exp(nu eta(z)), K_nu(nu z) ~ exp(-nu eta(z))."""
    s = math.sqrt(1.0 + z * z)
    return s + math.log(z / (1.0 + s))


def bessel_i(nu, x):
    """I_nu(x) by mp.besseli.  For |nu| > x/2 mpmath's default first tries an
    asymptotic expansion that cannot succeed and is slow at high precision, so
    ask directly for the (convergent, here positive or finitely alternating)
    power series.  Both paths are mpmath's own besseli; they are cross-checked."""
    return mp.besseli(nu, x, force_series=bool(abs(nu) > x / 2))


def k_direct_limit(x):
    """Largest m for which K_{m+1/2}(x) is taken from mp.besselk directly.
    For half-integer order mpmath's 2F0 representation terminates after m+1
    positive terms; we allow enough terms.  Above this order the reflection
    formula is cheaper and does not cancel (I_nu(x) << I_{-nu}(x))."""
    return int(max(100, math.ceil(1.6 * x)))


def k_reflection_extra(m, x):
    """Decimal digits lost in (I_{-nu} - I_nu) for nu = m+1/2."""
    nu = m + 0.5
    if x <= 0:
        return 12
    e = 2.0 * nu * eta_u(x / nu) / LN10
    return int(max(0.0, e)) + 12


def neg_series_excess(m, x):
    """log10(max |term| / first term) of the power series of I_{-nu}(x),
    nu = m + 1/2:  t_j = z^j / (j! (1-nu)_j), z = x^2/4, which alternates for
    j < nu.  mpmath sums it in fixed point relative to the first term and does
    not account for this growth, so that many digits (typically up to ~1.5x)
    can be lost silently; the caller adds 2x this plus a margin."""
    nu = m + 0.5
    z = x * x / 4.0
    lz = math.log(z)

    def lt(j):
        if j < nu:
            return j * lz - math.lgamma(j + 1) - math.lgamma(nu) + math.lgamma(nu - j)
        return (j * lz - math.lgamma(j + 1) + math.log(math.pi) - math.lgamma(nu)
                - math.lgamma(j + 1 - nu))

    cands = {0, m, m + 1}
    disc = (nu + 1) ** 2 - 4 * z
    if disc > 0:
        j1 = int(((nu - 1) - math.sqrt(disc)) / 2)
        cands |= {j1 - 1, j1, j1 + 1, j1 + 2}
    else:
        cands.add(m - 1)
    j2 = int((nu - 2 + math.sqrt(nu * nu + 4 * z)) / 2)
    cands |= {j2, j2 + 1}
    best = max(lt(j) for j in cands if j >= 0)
    return max(0.0, best / LN10)


def besselk_direct(m, x):
    return mp.besselk(mpf(m) + mpf(0.5), x, maxterms=max(6000, 2 * m + 200))


def besselk_reflection(m, x, dps):
    """K_{m+1/2}(x) = (-1)^m pi/2 (I_{-nu}(x) - I_nu(x)), evaluated with enough
    extra digits for the subtraction.  Returns (K, I_nu(x))."""
    nu = mpf(m) + mpf(0.5)
    xf = float(x)
    wp = dps + k_reflection_extra(m, xf)
    extra_neg = int(2 * neg_series_excess(m, xf)) + 15 if nu > x / 2 else 0
    with mp.workdps(wp + extra_neg):
        im = bessel_i(-nu, x)
    with mp.workdps(wp):
        ip = bessel_i(nu, x)
        kv = (im - ip) * mp.pi / 2
        if m % 2:
            kv = -kv
    return kv, ip


def k_and_i(m, x, dps, mode="auto"):
    """(K_nu(x), I_nu(x)) at working precision dps."""
    nu = mpf(m) + mpf(0.5)
    if mode == "auto":
        mode = "direct" if m <= k_direct_limit(float(x)) else "reflect"
    if mode == "direct":
        with mp.workdps(dps):
            return besselk_direct(m, x), bessel_i(nu, x)
    return besselk_reflection(m, x, dps)


def cm_single(P, m, dps, alt=False):
    """One coefficient c_m at precision dps, fully independently of the chunk
    code (uses besseli(..., derivative=1)).  alt=True swaps every
    implementation choice (other K path, other besseli path) for cross-checks."""
    with mp.workdps(dps + 10):
        if P.k == 0:
            return kelvin_cm(P, m)
        nu = mpf(m) + mpf(0.5)
        if alt:
            # swap the K path; the terminating besselk series costs O(m), so
            # above m = 30000 the swap is limited to the besseli branches
            mode = "reflect" if (m <= k_direct_limit(float(P.xR)) or m > 30000) else "direct"
            ii = lambda n, x: mp.besseli(n, x, force_series=not bool(abs(n) > x / 2))
        else:
            mode = "auto"
            ii = bessel_i
        kR, iR = k_and_i(m, P.xR, dps + 10, mode)
        if alt:
            iR = ii(nu, P.xR)
        i_s = ii(nu, P.xs)
        i_0 = ii(nu, P.x0)
        di_0 = mp.besseli(nu, P.x0, derivative=1)
        g = P.k * di_0 / mp.sqrt(P.R0) - i_0 / (2 * P.R0 * mp.sqrt(P.R0))
        c = (2 * m + 1) * i_s * kR / iR * g / mp.sqrt(P.rp)
        return c       # (at precision dps+10; do not round to the caller's)


def kelvin_cm(P, m):
    return m * mp.power(P.rp, m) * mp.power(P.R0, m - 1) / mp.power(P.R, 2 * m + 1)


def cm_chunk(args):
    """Worker: c_m for m in [m0, m1) with per-order precisions dps_list.
    I'_nu(kR0) = (I_{nu-1}(kR0) + I_{nu+1}(kR0))/2 from direct evaluations."""
    ci, floats, m0, m1, dps_list, guard = args
    t0 = time.time()
    top = max(dps_list) + guard
    with mp.workdps(top + 20):
        P = Params(floats)
    out = []
    if P.k == 0:
        for m in range(m0, m1):
            with mp.workdps(dps_list[m - m0] + guard):
                out.append((+kelvin_cm(P, m))._mpf_)
        return ci, m0, out, time.time() - t0

    def dps_of(m):
        m = min(max(m, m0), m1 - 1)
        return dps_list[m - m0] + guard

    i0 = {}   # order index j -> I_{j+1/2}(x0), j >= -1

    def I0(j):
        if j not in i0:
            d = max(dps_of(j - 1), dps_of(j), dps_of(j + 1))
            with mp.workdps(d):
                i0[j] = bessel_i(mpf(j) + mpf(0.5), P.x0)
        return i0[j]

    sq0 = None
    for m in range(m0, m1):
        d = dps_of(m)
        nu = mpf(m) + mpf(0.5)
        kR, iR = k_and_i(m, P.xR, d)
        with mp.workdps(d):
            i_s = bessel_i(nu, P.xs)
            di0 = (I0(m - 1) + I0(m + 1)) / 2
            sq0 = mp.sqrt(P.R0)
            g = P.k * di0 / sq0 - I0(m) / (2 * P.R0 * sq0)
            c = (2 * m + 1) * i_s * kR / iR * g / mp.sqrt(P.rp)
        out.append(c._mpf_)
        i0.pop(m - 2, None)
    return ci, m0, out, time.time() - t0


# --------------------------------------------------------------------------
# Profile evaluation
# --------------------------------------------------------------------------

def free_term(P, theta):
    """(k + 1/d)(R0 - r' cos t) e^{-kd}/d^2  (without the 1/(4 pi))."""
    h = mp.sin(theta / 2) ** 2
    d2 = P.z0 ** 2 + 4 * P.R0 * P.rp * h          # = R0^2 + r'^2 - 2 R0 r' cos t
    d = mp.sqrt(d2)
    num = P.z0 + 2 * P.rp * h                     # = R0 - r' cos t
    return (P.k + 1 / d) * num * mp.exp(-P.k * d) / d2


def dipole_sphere(P, theta):
    h = mp.sin(theta / 2) ** 2
    zr = P.z0 + 2 * P.zb
    r1 = mp.sqrt(P.z0 ** 2 + 4 * P.R0 * (P.R0 - P.z0) * h)
    r2 = mp.sqrt(zr ** 2 + 4 * P.R0 * (P.R0 + zr) * h)
    return (P.z0 * (P.k + 1 / r1) * mp.exp(-P.k * r1) / r1 ** 2
            + zr * (P.k + 1 / r2) * mp.exp(-P.k * r2) / r2 ** 2) / (4 * mp.pi)


def dipole_planar(P, rho):
    zr = P.z0 + 2 * P.zb
    r1 = mp.sqrt(rho ** 2 + P.z0 ** 2)
    r2 = mp.sqrt(rho ** 2 + zr ** 2)
    return (P.z0 * (P.k + 1 / r1) * mp.exp(-P.k * r1) / r1 ** 2
            + zr * (P.k + 1 / r2) * mp.exp(-P.k * r2) / r2 ** 2) / (4 * mp.pi)


def kelvin_closed(P, theta):
    """k = 0 only: closed form of the whole profile (point-charge Kelvin image):
    sum_m m t^m P_m(x) = t (x - t) / (1 - 2 x t + t^2)^{3/2}."""
    x = mp.cos(theta)
    t = P.rp * P.R0 / P.R ** 2
    img = t * (x - t) / (1 - 2 * x * t + t * t) ** mpf(1.5) / (P.R * P.R0)
    return (free_term(P, theta) + img) / (4 * mp.pi)


def flux_closed(P):
    """F = R0^2 sinh(kr')/(kr') [ -d/dr(e^{-kr}/r) + e^{-kR}/sinh(kR) d/dr(sinh(kr)/r) ]_{r=R0}."""
    if P.k == 0:
        return mpf(1)
    k, r = P.k, P.R0
    a = mp.exp(-k * r) * (k * r + 1) / r ** 2
    b = (k * r * mp.cosh(k * r) - mp.sinh(k * r)) / r ** 2
    return r ** 2 * mp.sinh(P.xs) / P.xs * (a + mp.exp(-P.xR) / mp.sinh(P.xR) * b)


BOOST = [0.0]

# worker-global coefficient storage for the summation phase (inherited by fork)
COEF = {}


def sum_unit(args):
    """Sum the series for one (case, distance).  Returns value and error bounds."""
    ci, si, floats, s, prec = args
    C, CD = COEF[ci]
    t0 = time.time()
    with mp.workdps(prec + 10):
        P = Params(floats)
        theta = mpf(s) / P.R0
    with mp.workdps(prec):
        x = mp.cos(theta)
        total = free_term(P, theta)
        p_prev, p_cur = mpf(0), mpf(1)
        stop_at = None
        status = "need_more"
        m_end = None
        for m in range(len(C)):
            if m == 0:
                pm = mpf(1)
            elif m == 1:
                pm = +x
            else:
                pm = ((2 * m - 1) * x * p_cur - (m - 1) * p_prev) / m
            if m >= 1:
                p_prev, p_cur = p_cur, pm
            else:
                p_cur = pm
            cm = C[m]
            total += cm * pm
            if m < 20:
                continue
            q = cm / C[m - 1]
            if q >= 1:
                if stop_at is not None:
                    raise AssertionError("case %d s=%r: c_m not decreasing at m=%d" % (ci, s, m))
                continue
            ok = cm * q / (1 - q) < STOP_REL * abs(total)
            if stop_at is None:
                if ok:
                    stop_at = m
            else:
                if not ok:
                    raise AssertionError("case %d s=%r: tail criterion lost at m=%d" % (ci, s, m))
                if m >= stop_at + max(EXTRA_TERMS, stop_at // 50):
                    m_end = m
                    status = "ok"
                    break
        res = {"ci": ci, "si": si, "status": status, "time": time.time() - t0}
        if status != "ok":
            res["terms_avail"] = len(C)
            return res
        # tail bound: ratios over the last stretch must be < 1 and (geometric
        # tail) non-increasing on the whole; bound with the largest ratio seen
        # there and the asymptotic (Kelvin) ratio t (m+1)/m, whichever is larger.
        ratios = [C[m] / C[m - 1] for m in range(max(21, stop_at - 200), m_end + 1)]
        q = max(ratios)
        assert q < 1
        t_asym = P.rp * P.R0 / P.R ** 2 * (m_end + 1) / m_end
        q = max(q, t_asym)
        # the last few hundred ratios are close to constant (geometric tail)
        tail_r = ratios[-EXTRA_TERMS:]
        assert max(tail_r) / min(tail_r) < 1 + 10 * (1 - min(tail_r)), "tail not geometric"
        trunc = C[m_end] * q / (1 - q)
        cm_err = mpf(0)
        leg_err = mpf(0)
        pw = {}
        for m in range(m_end + 1):
            d = CD[m]
            if d not in pw:
                pw[d] = mpf(10) ** (2 - d)
            cm_err += C[m] * pw[d]
            leg_err += (m + 1) * C[m]
        leg_err *= mpf(10) ** (2 - prec)
        err = (trunc + cm_err + leg_err) / (4 * mp.pi)
        val = total / (4 * mp.pi)
        res.update(value=val, err=err, terms=m_end + 1, qtail=q,
                   trunc=trunc / (4 * mp.pi), cm_err=cm_err / (4 * mp.pi),
                   leg_err=leg_err / (4 * mp.pi))
        return res


def series_profile(P, C, theta):
    """Plain evaluation with all available coefficients (for quad checks)."""
    x = mp.cos(theta)
    total = free_term(P, theta)
    p_prev, p_cur = mpf(1), +x
    total += C[0] + C[1] * x
    for m in range(2, len(C)):
        pm = ((2 * m - 1) * x * p_cur - (m - 1) * p_prev) / m
        p_prev, p_cur = p_cur, pm
        total += C[m] * pm
    return total / (4 * mp.pi)


# --------------------------------------------------------------------------
# Planning
# --------------------------------------------------------------------------

def sample_unit(args):
    """Coarse c_m profile (dps 30) used only for planning precision and terms."""
    ci, floats, mlist = args
    with mp.workdps(60):
        P = Params(floats)
    out = []
    for m in mlist:
        c = cm_single(P, m, 30)
        out.append((m, c._mpf_))
    return ci, out


def sample_orders(mhi):
    ms = set(range(0, 12))
    v = 12.0
    while v < mhi:
        ms.add(int(v))
        v *= 1.12
    ms.add(int(mhi))
    return sorted(ms)


def l10(v):
    v = abs(v)
    if v == 0:
        return -1e300
    return float(mp.log10(v))


class Plan(object):
    pass


def interp_log(samples, m):
    """log10 c at order m from the coarse profile (piecewise linear in m)."""
    for (ma, la), (mb, lb) in zip(samples[:-1], samples[1:]):
        if ma <= m <= mb:
            if mb == ma:
                return la
            return la + (lb - la) * (m - ma) / float(mb - ma)
    (ma, la), (mb, lb) = samples[-2], samples[-1]
    return lb + (lb - la) * (m - mb) / float(mb - ma)


def make_plan(ci, case, samples, max_terms, est_boost):
    """samples: list of (m, log10 c_m) (c_m > 0 only)."""
    floats = case_floats(case)
    pl = Plan()
    pl.ci, pl.case, pl.floats = ci, case, floats
    pl.dist = distances(floats)
    with mp.workdps(60):
        P = Params(floats)
        pl.k = float(P.k)
        pl.xR = float(P.xR)
        pl.x0 = float(P.x0)
        geo = float(P.R / (P.z0 + 2 * P.zb))
        # lower-bound-ish estimate of |R(s)| * 4 pi for each distance
        est = []
        for s in pl.dist:
            th = mpf(s) / P.R0
            f = free_term(P, th)
            dp = dipole_sphere(P, th) * 4 * mp.pi
            est.append(l10(min(f, dp)) - math.log10(geo) - 5 - est_boost.get((ci, s), 0)
                       - BOOST[0])
    pl.est = est
    lmax = max(l for m, l in samples)
    pl.lmax = lmax
    # sum_m c_m and sum_m (m+1) c_m from the profile (upper-ish estimates)
    s0 = 0.0
    s1 = 0.0
    for i, (m, l) in enumerate(samples):
        lo = samples[i - 1][0] if i > 0 else m
        hi = samples[i + 1][0] if i + 1 < len(samples) else m
        w = max(1.0, (hi - lo) / 2.0)
        s0 += w * 10.0 ** (l - lmax)
        s1 += w * (m + 1) * 10.0 ** (l - lmax)
    ls0 = lmax + math.log10(s0)
    ls1 = lmax + math.log10(s1)
    # decay ratio in the tail (per term), from the last samples
    (ma, la), (mb, lb) = samples[-2], samples[-1]
    slope = (lb - la) / float(mb - ma)           # log10 per term, < 0
    pl.slope = slope
    qf = 10.0 ** slope
    ltail = math.log10(qf / (1 - qf)) if qf < 1 else 99.0
    pl.need = []
    pl.feasible = []
    pl.prec = []
    for e in est:
        # smallest m with c_m * q/(1-q) < 1e-40 |R| (predicted), plus margins
        target = e - 40 - ltail - 1
        m = None
        for (ma, la), (mb, lb) in zip(samples[:-1], samples[1:]):
            if lb < target and la >= target:
                m = ma + (la - target) / (la - lb) * (mb - ma)
                break
        if m is None:
            if samples[-1][1] < target:
                m = 0
            else:
                m = samples[-1][0] + (target - samples[-1][1]) / slope
        m = int(m * 1.03) + 2 * EXTRA_TERMS + 50
        pl.need.append(m)
        pl.feasible.append(m <= max_terms)
        # Legendre/summation precision: rounding ~ 1e-prec * sum (m+1) c_m
        pl.prec.append(int(max(MIN_DPS, math.ceil(ls1 - e + 38))))
    feas = [i for i in range(len(est)) if pl.feasible[i]]
    pl.M = max(pl.need[i] for i in feas)
    emin = min(est[i] for i in feas)
    # coefficient precision at the top of the profile
    pl.Pc = int(max(MIN_DPS, math.ceil(lmax - emin + math.log10(pl.M) + 28)))
    pl.guard = int(max(0, math.ceil(-2 * math.log10(pl.x0)))) + 5 if pl.k > 0 else 5
    pl.dps = []
    j = 0
    for m in range(pl.M):
        while j + 2 < len(samples) and samples[j + 1][0] < m:
            j += 1
        (ma, la), (mb, lb) = samples[j], samples[j + 1]
        l = la + (lb - la) * (m - ma) / float(mb - ma)
        pl.dps.append(int(max(MIN_DPS, min(pl.Pc, math.ceil(pl.Pc + l - lmax + 10)))))
    pl.ls0 = ls0
    return pl


def chunk_jobs(pl, m_lo, m_hi, size=1500):
    jobs = []
    for a in range(m_lo, m_hi, size):
        b = min(m_hi, a + size)
        dl = pl.dps[a:b]
        # rough cost for scheduling (bigger first)
        cost = sum(d ** 1.3 for d in dl) * (4 if pl.k > 0 else 0.3)
        if pl.k > 0:
            mk = k_direct_limit(pl.xR)
            for m in range(a, min(b, mk + 1)):
                cost += (m + 100) * 0.05 * dl[m - a] ** 1.3 / 50.0
        jobs.append((cost, (pl.ci, pl.floats, a, b, dl, pl.guard)))
    return jobs


# --------------------------------------------------------------------------
# Main
# --------------------------------------------------------------------------

def fmt(v):
    if v is None:
        return "nan"
    return mp.nstr(v, OUT_DIGITS, min_fixed=1, max_fixed=0, strip_zeros=False)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", default="", help="comma list of case names (default: all)")
    ap.add_argument("--max-terms", type=int, default=800000)
    ap.add_argument("--procs", type=int, default=2)
    ap.add_argument("--outdir", default=HERE)
    ap.add_argument("--no-write", action="store_true")
    ap.add_argument("--boost", type=float, default=0.0,
                    help="validation only: assume |R| smaller by 10^boost everywhere "
                         "(more precision and terms)")
    args = ap.parse_args()

    BOOST[0] = args.boost
    cases = list(CASES)
    if args.cases:
        want = args.cases.split(",")
        cases = [c for c in CASES if c[0] in want]
    mp.dps = 60
    log("mpmath %s backend %s, %d cases, %d processes, max terms %d"
        % (mpmath.__version__, mpmath.libmp.BACKEND, len(cases), args.procs, args.max_terms))

    pool = multiprocessing.Pool(args.procs)

    # ---- coarse profiles ----
    samp_jobs = []
    for ci, case in enumerate(cases):
        floats = case_floats(case)
        with mp.workdps(40):
            P = Params(floats)
            geo = float(P.R / (P.z0 + 2 * P.zb))
        # orders up to where even the far side would be converged, capped
        rate = math.log(float(P.R ** 2 / (P.rp * P.R0))) / LN10   # Kelvin decay, log10/term
        with mp.workdps(40):
            emin = l10(free_term(P, mp.pi)) - math.log10(geo) - 5
        mhi = min(1.5 * args.max_terms, (60 + 60 - emin) / rate + 3 * (P.xR + 10))
        mhi = max(mhi, 200)
        samp_jobs.append((ci, floats, sample_orders(mhi)))
    samples = {}
    for ci, out in pool.imap_unordered(sample_unit, samp_jobs):
        s = [(m, l10(mp.make_mpf(t))) for m, t in out]
        for m, l in s:
            if not (l > -1e299 or (m == 0 and cases[ci][2] == "0")):
                raise AssertionError("%s: c_%d not positive" % (cases[ci][0], m))
        samples[ci] = [(m, l) for m, l in s if l > -1e299]
        log("profile %-20s sampled %d orders up to %d" % (cases[ci][0], len(s), s[-1][0]))

    est_boost = {}
    results = {}
    coef_time = {}
    sum_time = {}
    pending = list(range(len(cases)))
    attempt = 0
    plans = {}
    while pending:
        attempt += 1
        if attempt > 3:
            raise AssertionError("could not reach the target accuracy for %s"
                                 % [cases[c][0] for c in pending])
        for ci in pending:
            pl = make_plan(ci, cases[ci], samples[ci], args.max_terms, est_boost)
            plans[ci] = pl
            log("plan %-20s k=%.4g kR=%.4g M=%d Pc=%d guard=%d sum-prec=%d..%d infeasible=%d"
                % (cases[ci][0], pl.k, pl.xR, pl.M, pl.Pc, pl.guard,
                   min(pl.prec), max(pl.prec), pl.feasible.count(False)))
        jobs = []
        for ci in pending:
            jobs += chunk_jobs(plans[ci], 0, plans[ci].M)
        jobs.sort(key=lambda j: -j[0])
        total_cost = sum(j[0] for j in jobs)
        parts = {ci: {} for ci in pending}
        done_cost = 0.0
        last = time.time()
        for ci, m0, out, dt in pool.imap_unordered(cm_chunk, [j[1] for j in jobs]):
            parts[ci][m0] = out
            coef_time[ci] = coef_time.get(ci, 0.0) + dt
            done_cost += 1
            if time.time() - last > 20:
                log("coefficients: %d/%d chunks" % (done_cost, len(jobs)))
                last = time.time()
        for ci in pending:
            C = []
            for m0 in sorted(parts[ci]):
                C += [mp.make_mpf(t) for t in parts[ci][m0]]
            pl = plans[ci]
            assert len(C) == pl.M
            for m, c in enumerate(C):
                if not (c > 0 or (m == 0 and pl.k == 0)):
                    raise AssertionError("%s: c_%d = %s not positive" % (pl.case[0], m, c))
            COEF[ci] = (C, pl.dps)
            log("coefficients %-20s %d terms in %.1f s (cpu)" % (pl.case[0], len(C), coef_time[ci]))
        # ---- cross-checks of the coefficient evaluation at sample orders ----
        xjobs = []
        for ci in pending:
            pl = plans[ci]
            mk = k_direct_limit(pl.xR) if pl.k > 0 else 0
            ms = {0, 1, 2, 7, mk - 1, mk, mk + 1, mk + 2, pl.M // 3, pl.M // 2, pl.M - 1}
            if pl.k > 0:
                for frac in (0.25, 0.5, 0.75):
                    ms.add(int(frac * mk))
                # reflection region, where the alternative K path is the
                # (independent) terminating besselk series
                hi = min(pl.M - 1, 30000, 12 * mk)
                for j in range(12):
                    ms.add(int(mk + 1 + (hi - mk - 1) * (j / 11.0) ** 2))
            ms = sorted(m for m in ms if 0 <= m < pl.M)
            xjobs.append((ci, pl.floats, ms, [pl.dps[m] + pl.guard for m in ms]))
        for ci, rows in pool.imap_unordered(cross_check_unit, xjobs):
            C, CD = COEF[ci]
            worst = 0.0
            for m, a, b in rows:
                a = mp.make_mpf(a)
                b = mp.make_mpf(b)
                for v in (a, b):
                    if C[m] == 0:
                        assert v == 0
                        continue
                    rel = abs(v / C[m] - 1)
                    tol = mpf(10) ** (-(CD[m] - 4))
                    if rel > tol:
                        raise AssertionError("%s: cross-check failed at m=%d: rel %s > %s"
                                             % (cases[ci][0], m, mp.nstr(rel, 5), mp.nstr(tol, 3)))
                    worst = max(worst, float(rel / tol))
            log("cross-check %-20s %d orders ok (worst %.2g of tolerance)" % (cases[ci][0], len(rows), worst))

        # ---- summation ----
        pool.close()
        pool.join()
        pool = multiprocessing.Pool(args.procs)   # fork again so workers see COEF
        sjobs = []
        for ci in pending:
            pl = plans[ci]
            for si, s in enumerate(pl.dist):
                if pl.feasible[si]:
                    sjobs.append((pl.need[si] * pl.prec[si], (ci, si, pl.floats, s, pl.prec[si])))
                else:
                    results[(ci, si)] = None
        sjobs.sort(key=lambda j: -j[0])
        new_pending = set()
        for r in pool.imap_unordered(sum_unit, [j[1] for j in sjobs]):
            ci, si = r["ci"], r["si"]
            pl = plans[ci]
            s = pl.dist[si]
            sum_time[ci] = sum_time.get(ci, 0.0) + r["time"]
            if r["status"] != "ok":
                log("  %s s=%r: series not converged within %d terms" % (pl.case[0], s, r["terms_avail"]))
                est_boost[(ci, s)] = est_boost.get((ci, s), 0) + 20
                new_pending.add(ci)
                continue
            val, err = r["value"], r["err"]
            dig = -l10(err / val) if val > 0 else -99
            r["digits"] = dig
            results[(ci, si)] = r
            if not (val > 0):
                raise AssertionError("%s s=%r: R <= 0 (%s)" % (pl.case[0], s, val))
            if dig < OUT_DIGITS + 2:
                log("  %s s=%r: only %.1f digits (trunc %s cm %s leg %s), retrying with more precision"
                    % (pl.case[0], s, dig, mp.nstr(r["trunc"] / val, 3),
                       mp.nstr(r["cm_err"] / val, 3), mp.nstr(r["leg_err"] / val, 3)))
                est_boost[(ci, s)] = est_boost.get((ci, s), 0) + (OUT_DIGITS + 12 - dig)
                new_pending.add(ci)
        for ci in sorted(set(pending) - new_pending):
            pl = plans[ci]
            got = [results[(ci, si)] for si in range(len(pl.dist))]
            terms = max(r["terms"] for r in got if r)
            mind = min(r["digits"] for r in got if r)
            log("DONE %-20s max terms %7d, min digits %.1f, coef %.1f s + sum %.1f s (cpu), %d nan"
                % (pl.case[0], terms, mind, coef_time[ci], sum_time.get(ci, 0.0),
                   sum(1 for r in got if r is None)))
        pending = sorted(new_pending)
    pool.close()
    pool.join()

    # ---------------- self-checks ----------------
    names = [c[0] for c in cases]
    idx = {n: i for i, n in enumerate(names)}
    mp.dps = 60

    # flux
    flux = {}
    for ci, case in enumerate(cases):
        P = Params(case_floats(case))
        extra = int(max(0, -3 * math.log10(float(P.x0)))) if P.k > 0 else 0
        with mp.workdps(80 + extra):
            P = Params(case_floats(case))
            F = flux_closed(P)
        flux[ci] = +F
        assert flux[ci] > 0

    for n in ("paper_R10", "sigma_a_zero_R10"):
        if n not in idx:
            continue
        ci = idx[n]
        C, CD = COEF[ci]
        with mp.workdps(40):
            P = Params(case_floats(cases[ci]))
            f = lambda t: series_profile(P, C, t) * mp.sin(t)
            zt = P.z0 / P.R0
            pts = [mpf(0), zt / 2, zt, 2 * zt, 4 * zt, 8 * zt]
            pts = [p for p in pts if p < 1] + [mpf(1), mp.pi / 2, mp.pi]
            Fq = 2 * mp.pi * P.R0 ** 2 * mp.quad(f, pts)
            rel = abs(Fq / flux[ci] - 1)
            # positivity of the profile on a fine grid
            grid_min = min(series_profile(P, C, mp.pi * j / 200) for j in range(201))
        log("flux check %-18s quad %s closed %s rel diff %s; min R on 201-point grid %s"
            % (n, mp.nstr(Fq, 25), mp.nstr(flux[ci], 25), mp.nstr(rel, 3), mp.nstr(grid_min, 5)))
        assert rel < mpf("1e-20"), "flux check failed for %s" % n
        assert grid_min > 0

    # k = 0 closed form
    for ci, case in enumerate(cases):
        if case[2] != "0":
            continue
        pl = plans[ci]
        worst = mpf(0)
        for si, s in enumerate(pl.dist):
            r = results[(ci, si)]
            if r is None:
                continue
            with mp.workdps(pl.prec[si]):
                P = Params(case_floats(case))
                ref = kelvin_closed(P, mpf(s) / P.R0)
            rel = abs(r["value"] / ref - 1)
            worst = max(worst, rel)
            assert rel < mpf(10) ** -32, "%s s=%r: series vs Kelvin closed form %s" % (case[0], s, rel)
        log("closed-form check %-18s series vs Kelvin point image: worst rel %s" % (case[0], mp.nstr(worst, 3)))

    # tiny sigma_a vs zero
    if "sigma_a_tiny_R10" in idx and "sigma_a_zero_R10" in idx:
        a, b = idx["sigma_a_tiny_R10"], idx["sigma_a_zero_R10"]
        assert plans[a].dist == plans[b].dist
        worst = mpf(0)
        for si in range(len(plans[a].dist)):
            ra, rb = results[(a, si)], results[(b, si)]
            rel = abs(ra["value"] / rb["value"] - 1)
            worst = max(worst, rel)
            assert rel < mpf("1e-6"), "tiny vs zero at s=%r: %s" % (plans[a].dist[si], rel)
        log("continuity check sigma_a_tiny_R10 vs sigma_a_zero_R10: worst rel %s" % mp.nstr(worst, 3))

    # ---------------- output ----------------
    elapsed = time.time() - T_START
    if args.no_write:
        log("not writing (--no-write); total %.1f s" % elapsed)
        return
    cmd = "/usr/bin/python3 tests/data/make_sphere_reference.py" + \
        ("" if len(sys.argv) == 1 else " " + " ".join(sys.argv[1:]))
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    hdr = [
        "# Exact (diffusion, extrapolated-boundary) sphere reflectance reference profiles.",
        "# Generated by: %s   (from the repository root)" % cmd,
        "# mpmath %s (backend %s), Python %s, date %s, run time %.0f s"
        % (mpmath.__version__, mpmath.libmp.BACKEND, sys.version.split()[0], stamp, elapsed),
        "# Series coefficients from direct mp.besseli/mp.besselk evaluations; working precision",
        "# per distance chosen so that the bounded error is < 1e-32 relative (min dps %d)." % MIN_DPS,
        "# Units: lengths mm, coefficients 1/mm, reflectance per unit source power 1/mm^2.",
        "# exact = series (nan where not computed: needs > %d terms), exact_digits = estimated"
        % args.max_terms,
        "# correct significant digits of exact (capped at %d), terms = series terms summed." % OUT_DIGITS,
    ]
    with open(os.path.join(args.outdir, "sphere_reference.csv"), "w") as fh:
        fh.write("\n".join(hdr) + "\n")
        fh.write("case,sigma_s,sigma_a,eta,radius_mm,distance_mm,exact,dipole_sphere,"
                 "dipole_planar,terms,exact_digits\n")
        for ci, case in enumerate(cases):
            pl = plans[ci]
            fl = case_floats(case)
            for si, s in enumerate(pl.dist):
                r = results[(ci, si)]
                with mp.workdps(60):
                    P = Params(fl)
                    th = mpf(s) / P.R0
                    ds = dipole_sphere(P, th)
                    dpl = dipole_planar(P, mpf(s))
                fh.write(",".join([case[0]] + [repr(v) for v in fl] + [repr(s),
                         fmt(r["value"]) if r else "nan", fmt(ds), fmt(dpl),
                         str(r["terms"]) if r else "0",
                         str(min(OUT_DIGITS, int(math.floor(r["digits"])))) if r else "0"]) + "\n")
    with open(os.path.join(args.outdir, "sphere_reference_peaks.csv"), "w") as fh:
        fh.write("# Peak (maximum over the listed distances) of the exact profile; always at distance 0.\n")
        fh.write("# Generated together with sphere_reference.csv (see README.md). Units 1/mm^2.\n")
        fh.write("case,peak\n")
        for ci, case in enumerate(cases):
            pl = plans[ci]
            vals = [(results[(ci, si)]["value"], s) for si, s in enumerate(pl.dist) if results[(ci, si)]]
            pk, spk = max(vals)
            assert spk == 0.0, "%s: peak not at s=0 (%r)" % (case[0], spk)
            fh.write("%s,%s\n" % (case[0], fmt(pk)))
    with open(os.path.join(args.outdir, "sphere_flux_reference.csv"), "w") as fh:
        fh.write("# Total flux F = 2 pi R0^2 int_0^pi R(theta) sin(theta) dtheta, closed form,\n")
        fh.write("# per unit source power (dimensionless). Generated with sphere_reference.csv.\n")
        fh.write("case,flux\n")
        for ci, case in enumerate(cases):
            fh.write("%s,%s\n" % (case[0], fmt(flux[ci])))
    log("wrote files to %s; total %.1f s" % (args.outdir, elapsed))


def cross_check_unit(args):
    """Recompute c_m at selected orders two independent ways (derivative=1 for
    I', and once with every Bessel path swapped: K by the other formula,
    besseli through the other mpmath branch)."""
    ci, floats, ms, dpss = args
    with mp.workdps(max(dpss) + 30):
        P = Params(floats)
    rows = []
    for m, d in zip(ms, dpss):
        a = cm_single(P, m, d + 5, alt=False)
        b = cm_single(P, m, d + 5, alt=True)
        rows.append((m, a._mpf_, b._mpf_))
    return ci, rows


if __name__ == "__main__":
    main()
