#!/usr/bin/python3
"""Independent reference for the exitance of a sphere under a distant collimated
light (issue #11):

    B(gamma)/E0 = alpha' R0^2  Int  R(theta(x_i, x_o)) Ft(eta, mu_i) max(mu_i, 0) dOmega_i

Run with Debian's python3 and python3-numpy, python3-scipy, python3-mpmath:

    /usr/bin/python3 tests/data/make_lit_reference.py

It writes tests/data/lit_reference.csv (see README.md in this directory).

Method (shares no code or method with the C++ under test, which uses
Funk-Hecke for the correction series and (theta, phi)-about-x_o quadrature):

* Kernel coefficients c_m of the exact sphere solution (PHYSICS.md section 3)
  from direct mpmath Bessel values at every order: mp.besseli for I_nu and
  I'_nu (derivative=1), and K_{m+1/2} from its terminating closed form
  sqrt(pi/2x) e^-x sum_j (m+j)!/(j!(m-j)!) (2x)^-j (all terms positive).
  No order recurrences.  Kelvin closed form for sigma_a = 0.
* The kernel R(theta) is evaluated with numpy in x87 long double (float64 for
  comparison and for the energy check): the closed-form free term + the
  correction series summed by the upward three-term Legendre recurrence, as a
  function of h = sin^2(theta/2).  Checked against an mpmath
  evaluation (dps 30), against tests/data/sphere_reference.csv (where that has
  the case) and against the closed-form flux (c_0).
* The integral runs over entry points in LIGHT-centred coordinates: x_i at
  polar angle beta from l (mu_i = cos beta) and azimuth psi, with
  h = sin^2((gamma-beta)/2) + sin(gamma) sin(beta) sin^2(psi/2)
  (cancellation-free), beta in [0, pi/2], psi in [0, pi] (x2).  Composite
  Gauss-Legendre panels graded geometrically towards the kernel peak
  (beta = gamma, psi = 0): the panel sizes follow the exact distance of the
  kernel's complex singularity (h = -z0^2/(4R0^2)).  Every value is computed
  twice, with two different gradings / node counts; the difference (plus a
  bound on the long-double rounding of the Legendre sum) is est_rel_err.
* Independent checks (asserted): scipy adaptive Gauss-Kronrod (nested
  scipy.integrate.quad) for dipole, chord and exact (free term + correction via
  a pure-Python Clenshaw sum) at selected angles; mpmath.quad at gamma = 0
  with the kernel in mpmath; energy: 2 pi R0^2 Int B sin(gamma) dgamma =
  alpha' F pi R0^2 Int_0^1 2 mu Ft dmu (F = 1 for sigma_a = 0, the closed-form
  flux otherwise); R0 = 100 at gamma = 0: exact within a few % of local.
"""

import argparse
import csv
import datetime
import math
import multiprocessing
import os
import sys
import time
import warnings

import numpy as np
import mpmath
from mpmath import mp, mpf
import scipy
import scipy.integrate

HERE = os.path.dirname(os.path.abspath(__file__))
T_START = time.time()

ANGLES = [0, 30, 60, 80, 85, 88, 89, 90, 91, 92, 95, 100, 110, 130, 150, 180]

# name, sigma_s', sigma_a, eta, R0 (decimal strings; the double of the string is the input)
CASES = [
    ("paper_R5", "1", "0.01", "1.3", "5"),
    ("paper_R10", "1", "0.01", "1.3", "10"),
    ("paper_R20", "1", "0.01", "1.3", "20"),
    ("skin1_red_R10", "0.74", "0.032", "1.3", "10"),
    ("sigma_a_zero_R10", "1", "0", "1.3", "10"),
    ("eta_one_R10", "1", "0.01", "1.0", "10"),
    ("eta_two_R10", "1", "0.01", "2.0", "10"),
    ("paper_R100", "1", "0.01", "1.3", "100"),
]
# name in tests/data/sphere_reference.csv for the kernel cross-check
SPHERE_REF_NAME = {"paper_R10": "paper_R10", "paper_R100": "paper_R100",
                   "skin1_red_R10": "skin1_red", "sigma_a_zero_R10": "sigma_a_zero_R10",
                   "eta_one_R10": "eta_one", "eta_two_R10": "eta_two"}

COEF_DPS = 30
EPS = 2.0 ** -52
EPS_LD = 2.0 ** -63
# quadrature settings: (nodes per panel, grading ratio, first panel / singularity distance)
QUAD_BASE = (20, 2.0, 0.5)
QUAD_FINE = (28, 1.6, 0.3)


def log(msg):
    sys.stderr.write("[%7.1fs] %s\n" % (time.time() - T_START, msg))
    sys.stderr.flush()


# --------------------------------------------------------------------------
# parameters and coefficients (mpmath)
# --------------------------------------------------------------------------

class MParams(object):
    def __init__(self, floats):
        ss, sa, eta, r0 = [mpf(v) for v in floats]
        self.ss, self.sa, self.eta, self.R0 = ss, sa, eta, r0
        self.st = ss + sa
        self.alpha = ss / self.st
        self.D = 1 / (3 * self.st)
        self.k = mp.sqrt(3 * sa * self.st)
        self.z0 = 1 / self.st
        fdr = -mpf("1.440") / eta ** 2 + mpf("0.710") / eta + mpf("0.668") + mpf("0.0636") * eta
        self.A = (1 + fdr) / (1 - fdr)
        self.zb = 2 * self.A * self.D
        self.R = r0 + self.zb
        self.rp = r0 - self.z0


def k_half(m, x):
    """K_{m+1/2}(x), terminating closed form (positive terms)."""
    s = mpf(0)
    t = mpf(1)
    tx = 2 * x
    for j in range(m + 1):
        s += t
        t = t * (m - j) * (m + j + 1) / ((j + 1) * tx)
    return mp.sqrt(mp.pi / tx) * mp.exp(-x) * s


def cm_mp(P, m):
    if P.k == 0:
        return m * P.rp ** m * P.R0 ** (m - 1) / P.R ** (2 * m + 1)
    nu = mpf(m) + mpf(1) / 2
    k = P.k
    i_s = mp.besseli(nu, k * P.rp)
    i_R = mp.besseli(nu, k * P.R)
    k_R = k_half(m, k * P.R)
    i_0 = mp.besseli(nu, k * P.R0)
    di_0 = mp.besseli(nu, k * P.R0, derivative=1)
    g = k * di_0 / mp.sqrt(P.R0) - i_0 / (2 * P.R0 * mp.sqrt(P.R0))
    return (2 * m + 1) * i_s * k_R / i_R * g / mp.sqrt(P.rp)


def coefficients(floats):
    """c_m until the geometric tail bound is below 1e-19 of the sum."""
    with mp.workdps(COEF_DPS):
        P = MParams(floats)
        C = []
        S = mpf(0)
        m = 0
        while True:
            c = cm_mp(P, m)
            assert c > 0 or (m == 0 and P.k == 0), "c_%d = %s" % (m, c)
            C.append(c)
            S += c
            if m > 20 and C[-2] > 0:
                q = c / C[-2]
                if q < 1 and c * q / (1 - q) < mpf("1e-19") * S:
                    break
            m += 1
        # cross-checks at a few orders: K closed form vs mp.besselk, I' vs (I_{nu-1}+I_{nu+1})/2
        if P.k > 0:
            for mm in sorted({0, 1, 5, min(60, len(C) - 1), len(C) // 2, len(C) - 1}):
                nu = mpf(mm) + mpf(1) / 2
                x = P.k * P.R
                if mm <= 60:
                    a = k_half(mm, x)
                    with mp.workdps(COEF_DPS + 40):
                        b = mp.besselk(nu, x)
                    assert abs(a / b - 1) < mpf(10) ** (-COEF_DPS + 3), ("K", mm, a, b)
                x0 = P.k * P.R0
                a = mp.besseli(nu, x0, derivative=1)
                b = (mp.besseli(nu - 1, x0) + mp.besseli(nu + 1, x0)) / 2
                assert abs(a / b - 1) < mpf(10) ** (-COEF_DPS + 3), ("I'", mm, a, b)
    return C


def flux_closed(P):
    """F = R0^2 sinh(kr')/(kr') [ -d/dr(e^{-kr}/r) + e^{-kR}/sinh(kR) d/dr(sinh(kr)/r) ]_{r=R0}."""
    k, r, rp, R = P.k, P.R0, P.rp, P.R
    if k == 0:
        return mpf(1)
    dfree = (k * r + 1) * mp.exp(-k * r) / r ** 2
    dsinh = (k * r * mp.cosh(k * r) - mp.sinh(k * r)) / r ** 2
    return r ** 2 * mp.sinh(k * rp) / (k * rp) * (dfree + mp.exp(-k * R) / mp.sinh(k * R) * dsinh)


def fresnel_t_mp(eta, mu):
    st2 = (1 - mu * mu) / (eta * eta)
    ct = mp.sqrt(1 - st2)
    return 2 * eta * mu * ct * (1 / (mu + eta * ct) ** 2 + 1 / (eta * mu + ct) ** 2)


# --------------------------------------------------------------------------
# float64 kernels
# --------------------------------------------------------------------------

def to_ld(v):
    return np.longdouble(mp.nstr(v, 25, strip_zeros=False))


class Case(object):
    def __init__(self, case, C):
        self.name = case[0]
        self.floats = tuple(float(v) for v in case[1:])
        with mp.workdps(40):
            P = MParams(self.floats)
            self.alpha = float(P.alpha)
            self.eta = float(P.eta)
            zv = P.z0 + 2 * P.zb
            self.zb = float(P.zb)
            # kernel constants in float64 and in x87 long double (80-bit, eps 1.1e-19)
            self.par = {}
            for dt, cv in ((np.float64, float), (np.longdouble, to_ld)):
                self.par[dt] = dict(k=cv(P.k), z0=cv(P.z0), zv=cv(zv), R0=cv(P.R0), rp=cv(P.rp),
                                    c=np.array([cv(v) for v in C], dtype=dt))
            self.k, self.z0, self.zv, self.R0, self.rp = [float(v) for v in (P.k, P.z0, zv, P.R0, P.rp)]
            self.local_sum = float((mp.exp(-P.k * P.z0) + mp.exp(-P.k * zv)) / 2)
        self.c = self.par[np.float64]["c"]
        M = len(self.c)
        self.M = M
        # Legendre recurrence constants: P_{m+1} = a_m x P_m - b_m P_{m-1}
        for dt in (np.float64, np.longdouble):
            m = np.arange(M, dtype=dt)
            self.par[dt]["ra"] = (2 * m + 1) / (m + 1)
            self.par[dt]["rb"] = m / (m + 1)
        # rounding bound of the Legendre sum per unit eps (absolute, in units of 4 pi R):
        # the upward recurrence has errors ~ m eps |P| at order m; the rounding of x = 1 - 2h is
        # common to all terms and only moves the (smooth, small) sum by S'(x) dx.
        m = np.arange(M, dtype=float)
        self.round_abs_per_eps = 4 * float(np.sum(self.c * (m + 2)))
        self.round_abs = EPS * self.round_abs_per_eps
        # nearest complex singularity of the kernels in h (the chord dipole's, h = -z0^2/(4R0^2))
        self.hw = self.z0 ** 2 / (4 * self.R0 ** 2)
        self.w = 2 * math.asinh(math.sqrt(self.hw))

    def ft(self, mu):
        eta = self.eta
        ct = np.sqrt(1 - (1 - mu * mu) / (eta * eta))
        return 2 * eta * mu * ct * (1 / (mu + eta * ct) ** 2 + 1 / (eta * mu + ct) ** 2)

    def kernels(self, h):
        """(exact, dipole, chord) kernels [1/mm^2] at h = sin^2(theta/2), in h's dtype
        (float64 or long double)."""
        q = self.par[h.dtype.type]
        k, z0, zv, R0, rp, c = q["k"], q["z0"], q["zv"], q["R0"], q["rp"], q["c"]
        ra, rb = q["ra"], q["rb"]
        pi4 = 4 * np.pi if h.dtype == np.float64 else 4 * np.arccos(np.longdouble(-1))
        # free term of the exact solution
        d2 = z0 * z0 + 4 * R0 * rp * h
        d = np.sqrt(d2)
        free = (k + 1 / d) * (z0 + 2 * rp * h) * np.exp(-k * d) / d2
        # correction series, upward recurrence in x = 1 - 2h
        x = 1 - 2 * h
        s = c[0] + c[1] * x
        p0 = np.ones_like(x)
        p1 = x.copy()
        tmp = np.empty_like(x)
        for m in range(1, self.M - 1):
            np.multiply(x, p1, out=tmp)
            tmp *= ra[m]
            p0 *= rb[m]
            tmp -= p0
            s += c[m + 1] * tmp
            p0, p1, tmp = p1, tmp, p0
        exact = (free + s) / pi4
        # dipole on the sphere (3-D distances)
        r1s = z0 * z0 + 4 * R0 * (R0 - z0) * h
        r2s = zv * zv + 4 * R0 * (R0 + zv) * h
        dip = self._dip(q, r1s, r2s) / pi4
        # chord dipole
        rho2 = 4 * R0 * R0 * h
        chord = self._dip(q, rho2 + z0 * z0, rho2 + zv * zv) / pi4
        return exact, dip, chord

    @staticmethod
    def _dip(q, r1s, r2s):
        k, z0, zv = q["k"], q["z0"], q["zv"]
        r1 = np.sqrt(r1s)
        r2 = np.sqrt(r2s)
        return (z0 * (k + 1 / r1) * np.exp(-k * r1) / r1s
                + zv * (k + 1 / r2) * np.exp(-k * r2) / r2s)


def graded_breaks(lo, hi, c, w0, r):
    """Breaks on [lo, hi] at c and c +- w0 r^j (geometric grading about c)."""
    br = [lo, hi]
    if lo < c < hi:
        br.append(c)
    t = w0
    while c - t > lo or c + t < hi:
        for v in (c - t, c + t):
            if lo < v < hi:
                br.append(v)
        t *= r
    br = np.array(sorted(set(br)))
    # merge slivers (panels much shorter than their neighbours at the ends)
    return br


_GL = {}


def gauss(n):
    if n not in _GL:
        _GL[n] = np.polynomial.legendre.leggauss(n)
    return _GL[n]


def panel_nodes(br, n):
    xg, wg = gauss(n)
    a = br[:-1]
    b = br[1:]
    mid = 0.5 * (a + b)
    half = 0.5 * (b - a)
    return (mid[:, None] + half[:, None] * xg[None, :]).ravel(), (half[:, None] * wg[None, :]).ravel()


def lit_values(cs, gamma, quad, ld=False):
    """(exact, dipole, chord) of B/E0 at gamma [rad], by the tensor product of
    graded GL rules in (beta, psi)."""
    n, r, f = quad
    half_pi = 0.5 * math.pi
    cb = min(gamma, half_pi)
    bbr = graded_breaks(0.0, half_pi, cb, f * cs.w, r)
    bx, bw = panel_nodes(bbr, n)
    sg = math.sin(gamma)
    H = []
    Wt = []
    seg = []
    for b, wb in zip(bx, bw):
        h0 = math.sin(0.5 * (gamma - b)) ** 2
        a = sg * math.sin(b)
        if a > 0:
            spsi = 2 * math.asinh(math.sqrt((h0 + cs.hw) / a))
        else:
            spsi = math.inf
        if f * spsi >= 0.5 * math.pi:
            pbr = np.array([0.0, 0.5 * math.pi, math.pi])
        else:
            pbr = graded_breaks(0.0, math.pi, 0.0, f * spsi, r)
        px, pw = panel_nodes(pbr, n)
        if ld:
            L = np.longdouble
            hh = np.sin((L(gamma) - L(b)) / 2) ** 2 + np.sin(L(gamma)) * np.sin(L(b)) * np.sin(px.astype(L) / 2) ** 2
        else:
            hh = h0 + a * np.sin(0.5 * px) ** 2
        mu = math.cos(b)
        fac = wb * 2 * float(cs.ft(np.array([mu]))[0]) * mu * math.sin(b)
        H.append(hh)
        Wt.append(pw * fac)
    H = np.concatenate(H)
    Wt = np.concatenate(Wt)
    out = np.zeros(3)
    CH = 1 << 15
    for i in range(0, len(H), CH):
        ks = cs.kernels(H[i:i + CH])
        for j in range(3):
            out[j] += float(np.dot(ks[j], Wt[i:i + CH].astype(H.dtype)))
    out *= cs.alpha * cs.R0 ** 2
    return out, len(H)


def entering_weight(cs):
    """Int_0^1 2 mu Ft(mu) dmu (mpmath)."""
    with mp.workdps(30):
        eta = mpf(cs.eta)
        return mp.quad(lambda mu: 2 * mu * fresnel_t_mp(eta, mu), [0, 1])


def local_value(cs, gdeg):
    if gdeg >= 90:
        return 0.0
    mu = math.cos(math.radians(gdeg))
    return float(cs.ft(np.array([mu]))[0]) * mu * cs.alpha * cs.local_sum


# --------------------------------------------------------------------------
# independent checks
# --------------------------------------------------------------------------

def scalar_kernels(cs):
    """Scalar (pure Python float) kernels: free term, correction (Clenshaw), dipole, chord."""
    k, z0, zv, R0, rp = cs.k, cs.z0, cs.zv, cs.R0, cs.rp
    c = [float(v) for v in cs.c]
    M = len(c)
    inv4pi = 1 / (4 * math.pi)

    def free(h):
        d2 = z0 * z0 + 4 * R0 * rp * h
        d = math.sqrt(d2)
        return (k + 1 / d) * (z0 + 2 * rp * h) * math.exp(-k * d) / d2 * inv4pi

    def corr(h):
        # Clenshaw for sum c_m P_m(x): alpha_m = (2m+1)x/(m+1), beta_m = -(m+1)/(m+2)
        x = 1 - 2 * h
        b1 = 0.0
        b2 = 0.0
        for m in range(M - 1, -1, -1):
            b0 = c[m] + (2 * m + 1) * x / (m + 1) * b1 - (m + 1) / (m + 2) * b2
            b2 = b1
            b1 = b0
        return b1 * inv4pi

    def dip_(r1s, r2s):
        r1 = math.sqrt(r1s)
        r2 = math.sqrt(r2s)
        return (z0 * (k + 1 / r1) * math.exp(-k * r1) / r1s
                + zv * (k + 1 / r2) * math.exp(-k * r2) / r2s) * inv4pi

    def dip(h):
        return dip_(z0 * z0 + 4 * R0 * (R0 - z0) * h, zv * zv + 4 * R0 * (R0 + zv) * h)

    def chord(h):
        rho2 = 4 * R0 * R0 * h
        return dip_(rho2 + z0 * z0, rho2 + zv * zv)

    return free, corr, dip, chord


def scipy_check(cs, gamma, kernel, peaked):
    """B/E0 by nested adaptive scipy.integrate.quad (QUADPACK Gauss-Kronrod).  The inner
    tolerance (1e-13) is near float64 resolution, so QUADPACK's roundoff warnings are
    silenced; the result is compared with the table, which is what counts."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", scipy.integrate.IntegrationWarning)
        return _scipy_check(cs, gamma, kernel, peaked)


def _scipy_check(cs, gamma, kernel, peaked):
    eta = cs.eta
    sg = math.sin(gamma)

    def ft(mu):
        ct = math.sqrt(1 - (1 - mu * mu) / (eta * eta))
        return 2 * eta * mu * ct * (1 / (mu + eta * ct) ** 2 + 1 / (eta * mu + ct) ** 2)

    def inner(b):
        h0 = math.sin(0.5 * (gamma - b)) ** 2
        a = sg * math.sin(b)
        g = lambda p: kernel(h0 + a * math.sin(0.5 * p) ** 2)
        pts = None
        if peaked and a > 0:
            s = 2 * math.asinh(math.sqrt((h0 + cs.hw) / a))
            pts = [v for v in (0.25 * s, 0.5 * s, s, 2 * s, 4 * s, 8 * s) if v < math.pi] or None
        v, e = scipy.integrate.quad(g, 0.0, math.pi, points=pts, epsabs=0.0, epsrel=1e-13, limit=400)
        mu = math.cos(b)
        return 2 * v * ft(mu) * mu * math.sin(b)

    cb = min(gamma, 0.5 * math.pi)
    pts = None
    if peaked:
        pts = [v for v in graded_breaks(0.0, 0.5 * math.pi, cb, cs.w, 2.0)[1:-1]]
    v, e = scipy.integrate.quad(inner, 0.0, 0.5 * math.pi, points=pts, epsabs=0.0,
                                epsrel=1e-12, limit=400)
    return v * cs.alpha * cs.R0 ** 2


def mp_kernel_exact(floats, C, dps=30):
    """Exact kernel in mpmath (for checks): returns a function of h."""
    P = MParams(floats)
    Cm = list(C)

    def R(h):
        h = mpf(h)
        d2 = P.z0 ** 2 + 4 * P.R0 * P.rp * h
        d = mp.sqrt(d2)
        free = (P.k + 1 / d) * (P.z0 + 2 * P.rp * h) * mp.exp(-P.k * d) / d2
        x = 1 - 2 * h
        p0, p1 = mpf(1), x
        s = Cm[0] + Cm[1] * x
        for m in range(1, len(Cm) - 1):
            p0, p1 = p1, ((2 * m + 1) * x * p1 - m * p0) / (m + 1)
            s += Cm[m + 1] * p1
        return (free + s) / (4 * mp.pi)
    return R, P


# --------------------------------------------------------------------------
# worker
# --------------------------------------------------------------------------

CS = {}


def job(args):
    """One table row: base and fine gradings with the kernel in long double (est_rel_err from
    their difference + the long-double rounding bound); float64 base for the log only."""
    ci, gdeg = args
    cs = CS[ci]
    g = math.radians(gdeg)
    t0 = time.time()
    base, nb = lit_values(cs, g, QUAD_BASE, ld=True)
    fine, nf = lit_values(cs, g, QUAD_FINE, ld=True)
    dbl, _ = lit_values(cs, g, QUAD_BASE, ld=False)
    diff = np.abs(base - fine) / np.abs(fine)
    ddiff = np.abs(dbl - fine) / np.abs(fine)
    B_round = cs.alpha * cs.R0 ** 2 * EPS_LD * cs.round_abs_per_eps / (4 * math.pi) * math.pi * cs.enter_T
    err = float(np.max(diff)) + B_round / abs(fine[0]) + 2e-16
    return ci, gdeg, fine, local_value(cs, gdeg), err, diff, ddiff, nb + nf, time.time() - t0


def energy_job(args):
    ci, gnodes = args
    cs = CS[ci]
    return ci, [lit_values(cs, g, QUAD_BASE)[0][0] for g in gnodes]


def init_worker(cases):
    CS.update(cases)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--procs", type=int, default=2)
    ap.add_argument("--cases", default="")
    ap.add_argument("--out", default=os.path.join(HERE, "lit_reference.csv"))
    ap.add_argument("--no-write", action="store_true")
    ap.add_argument("--mc-compare", default="", help="print ring averages vs this MC csv and exit")
    args = ap.parse_args()

    cases = CASES
    if args.cases:
        cases = [c for c in CASES if c[0] in args.cases.split(",")]
    log("mpmath %s (%s), numpy %s, scipy %s, %d cases, %d procs"
        % (mpmath.__version__, mpmath.libmp.BACKEND, np.__version__, scipy.__version__,
           len(cases), args.procs))

    # ---- coefficients ----
    allcs = {}
    Cmp = {}
    for ci, case in enumerate(cases):
        t0 = time.time()
        C = coefficients(case[1:])
        Cmp[ci] = C
        cs = Case(case, C)
        cs.enter_T = float(entering_weight(cs))
        allcs[ci] = cs
        log("coefficients %-18s M=%d in %.1f s; z0=%.6g zb=%.6g k=%.6g w=%.4g rad"
            % (case[0], cs.M, time.time() - t0, cs.z0, cs.zb, cs.k, cs.w))
    CS.update(allcs)

    if args.mc_compare:
        mc_compare(args.mc_compare, allcs, cases)
        return

    # ---- kernel checks ----
    with mp.workdps(40):
        for ci, case in enumerate(cases):
            cs = allcs[ci]
            P = MParams(cs.floats)
            # c_0 / flux: R0^2/2 (Int free sin + 2 c_0) = F
            f = lambda t: ((P.k + 1 / mp.sqrt(P.z0 ** 2 + 4 * P.R0 * P.rp * mp.sin(t / 2) ** 2))
                           * (P.z0 + 2 * P.rp * mp.sin(t / 2) ** 2)
                           * mp.exp(-P.k * mp.sqrt(P.z0 ** 2 + 4 * P.R0 * P.rp * mp.sin(t / 2) ** 2))
                           / (P.z0 ** 2 + 4 * P.R0 * P.rp * mp.sin(t / 2) ** 2) * mp.sin(t))
            zt = P.z0 / P.R0
            pts = [mpf(0)] + [zt * 2 ** j for j in range(-2, 8) if zt * 2 ** j < mp.pi] + [mp.pi]
            F = flux_closed(P)
            Fq = P.R0 ** 2 / 2 * (mp.quad(f, pts, maxdegree=10) + 2 * Cmp[ci][0])
            rel = abs(Fq / F - 1)
            log("flux check %-18s F=%s  quad(free)+c0: rel %s" % (case[0], mp.nstr(F, 20), mp.nstr(rel, 3)))
            assert rel < mpf("1e-14"), "flux check %s" % case[0]
            cs.F = float(F)
    for ci, case in enumerate(cases):
        cs = allcs[ci]
        with mp.workdps(COEF_DPS):
            Rm, P = mp_kernel_exact(cs.floats, Cmp[ci])
            hs = [cs.hw * t for t in (0, 0.1, 1, 10, 100, 1000)] + [0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0]
            hs = [v for v in hs if v <= 1.0]
            worst = 0.0
            for dt, eps, floor in ((np.float64, EPS, 1e-13), (np.longdouble, EPS_LD, 1e-17)):
                ex = cs.kernels(np.array(hs, dtype=dt))[0]
                for h, e in zip(hs, ex):
                    ref = Rm(h)
                    tol = floor + 2 * eps * cs.round_abs_per_eps / (4 * math.pi) / float(ref)
                    # (the shortest round-trip decimal of the float64 / long double value)
                    rel = abs(float(mpf(np.format_float_scientific(e, unique=True)) / ref - 1))
                    assert rel < tol, (case[0], dt, h, e, ref, rel)
                    worst = max(worst, rel / tol)
        log("kernel vs mpmath %-18s %d points, float64 and long double, ok (worst %.2g of tolerance)" % (case[0], len(hs), worst))
    check_sphere_reference(allcs, cases)

    # ---- main table ----
    jobs = [(ci, g) for ci in range(len(cases)) for g in ANGLES]
    jobs.sort(key=lambda j: -allcs[j[0]].M)
    res = {}
    pool = multiprocessing.Pool(args.procs, initializer=init_worker, initargs=(allcs,))
    for ci, g, vals, loc, err, diff, ddiff, npts, dt in pool.imap_unordered(job, jobs):
        res[(ci, g)] = (vals, loc, err)
        log("%-18s gamma=%5.1f exact=%.17g dipole=%.17g chord=%.17g local=%.6g err=%.2g "
            "(quad diffs %s; float64 diffs %s) %d pts %.1f s"
            % (cases[ci][0], g, vals[0], vals[1], vals[2], loc, err,
               " ".join("%.1e" % v for v in diff), " ".join("%.1e" % v for v in ddiff), npts, dt))

    # ---- energy checks ----
    ejobs = []
    gn = {}
    for ci, case in enumerate(cases):
        if case[0] not in ("sigma_a_zero_R10", "paper_R10", "skin1_red_R10"):
            continue
        cs = allcs[ci]
        gbr = graded_breaks(0.0, math.pi, 0.5 * math.pi, 0.5 * cs.w, 2.0)
        gx, gw = panel_nodes(gbr, 12)
        gn[ci] = (gx, gw)
        for part in np.array_split(np.arange(len(gx)), 2 * args.procs):
            ejobs.append((ci, list(gx[part])))
    evals = {}
    for ci, vals in pool.imap(energy_job, ejobs):
        evals.setdefault(ci, []).extend(vals)
    pool.close()
    pool.join()
    for ci in gn:
        cs = allcs[ci]
        gx, gw = gn[ci]
        tot = 2 * math.pi * cs.R0 ** 2 * float(np.sum(np.array(evals[ci]) * np.sin(gx) * gw))
        want = cs.alpha * cs.F * math.pi * cs.R0 ** 2 * cs.enter_T
        rel = tot / want - 1
        log("energy check %-18s 2pi R0^2 Int B sin = %.15g, alpha' F pi R0^2 Int 2mu Ft = %.15g "
            "(alpha'=%.6g, F=%.12g) rel %.2e" % (cases[ci][0], tot, want, cs.alpha, cs.F, rel))
        assert abs(rel) < 1e-9, "energy check failed for %s" % cases[ci][0]

    # ---- independent quadrature checks ----
    checks = {"paper_R10": [0, 30, 60, 88, 90, 92, 110, 180], "paper_R100": [0, 60, 90, 95],
              "sigma_a_zero_R10": [60, 90], "eta_two_R10": [89, 91], "eta_one_R10": [85],
              "skin1_red_R10": [90], "paper_R5": [100], "paper_R20": [80]}
    worst = {}
    for ci, case in enumerate(cases):
        cs = allcs[ci]
        free, corr, dip, chord = scalar_kernels(cs)
        for g in checks.get(case[0], []):
            t0 = time.time()
            gr = math.radians(g)
            vals, loc, err = res[(ci, g)]
            d = scipy_check(cs, gr, dip, True)
            c = scipy_check(cs, gr, chord, True)
            e = scipy_check(cs, gr, free, True)
            if case[0] != "paper_R100" or g == 0:   # (the pure-Python series is slow at M ~ 900)
                e += scipy_check(cs, gr, corr, False)
            else:
                e = None
            rels = [abs(d / vals[1] - 1), abs(c / vals[2] - 1)]
            if e is not None:
                rels.append(abs(e / vals[0] - 1))
            log("scipy check %-18s gamma=%g: rel diffs dipole %.2e chord %.2e exact %s (%.1f s)"
                % (case[0], g, rels[0], rels[1], "%.2e" % rels[2] if e is not None else "-",
                   time.time() - t0))
            for r in rels:
                assert r < 1e-9, "scipy check %s %g" % (case[0], g)
            worst[case[0]] = max(worst.get(case[0], 0.0), max(rels))
    # mpmath 1-D at gamma = 0 (the psi integral is trivial there)
    for ci, case in enumerate(cases):
        if case[0] not in ("paper_R10", "sigma_a_zero_R10", "skin1_red_R10"):
            continue
        cs = allcs[ci]
        t0 = time.time()
        with mp.workdps(20):
            Rm, P = mp_kernel_exact(cs.floats, [mpf(v) for v in Cmp[ci]])
            eta = mpf(cs.eta)
            f = lambda b: Rm(mp.sin(b / 2) ** 2) * fresnel_t_mp(eta, mp.cos(b)) * mp.cos(b) * mp.sin(b)
            wz = mpf(cs.w)
            pts = [mpf(0)] + [wz * 2 ** j for j in range(-1, 10) if wz * 2 ** j < mp.pi / 2] + [mp.pi / 2]
            v = 2 * mp.pi * P.alpha * P.R0 ** 2 * mp.quad(f, pts)
        rel = abs(float(v) / res[(ci, 0)][0][0] - 1)
        log("mpmath check %-18s gamma=0 exact: %s vs %.17g rel %.2e (%.1f s)"
            % (case[0], mp.nstr(v, 18), res[(ci, 0)][0][0], rel, time.time() - t0))
        assert rel < 1e-10

    # ---- sanity ----
    for ci, case in enumerate(cases):
        ex = [res[(ci, g)][0][0] for g in ANGLES]
        for g0, g1, a, b in zip(ANGLES, ANGLES[1:], ex, ex[1:]):
            if g0 >= 30:
                assert b < a, "%s: exact not decreasing %g -> %g" % (case[0], g0, g1)
        for j in range(3):
            assert all(res[(ci, g)][0][j] > 0 for g in ANGLES)
        if case[0] == "paper_R100":
            e0, l0 = res[(ci, 0)][0][0], res[(ci, 0)][1]
            log("R0=100 gamma=0: exact/local = %.6f" % (e0 / l0))
            assert abs(e0 / l0 - 1) < 0.05
    for ci, case in enumerate(cases):
        log("%-18s exact/local at 0: %.6f; B(0) exact %.6g dipole %.6g chord %.6g local %.6g; max est_rel_err %.2g"
            % (case[0], res[(ci, 0)][0][0] / res[(ci, 0)][1], res[(ci, 0)][0][0], res[(ci, 0)][0][1],
               res[(ci, 0)][0][2], res[(ci, 0)][1], max(res[(ci, g)][2] for g in ANGLES)))

    elapsed = time.time() - T_START
    if args.no_write:
        log("done (not writing), %.0f s" % elapsed)
        return
    cmd = "/usr/bin/python3 tests/data/make_lit_reference.py" + \
        ("" if len(sys.argv) == 1 else " " + " ".join(sys.argv[1:]))
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    with open(args.out, "w") as fh:
        fh.write("# Exitance B(gamma)/E0 of a diffusing sphere under a distant collimated light (issue #11):\n")
        fh.write("# B/E0 = alpha' R0^2 Int R(theta) Ft(eta,mu_i) max(mu_i,0) dOmega_i, gamma = angle(normal, light).\n")
        fh.write("# Generated by: %s   (from the repository root)\n" % cmd)
        fh.write("# mpmath %s (backend %s, coefficients at dps %d), numpy %s, scipy %s, Python %s, %s, run time %.0f s\n"
                 % (mpmath.__version__, mpmath.libmp.BACKEND, COEF_DPS, np.__version__, scipy.__version__,
                    sys.version.split()[0], stamp, elapsed))
        fh.write("# Kernels R in 1/mm^2 per unit source: exact = sphere series (PHYSICS.md 3), dipole = dipole with 3-D\n")
        fh.write("# distances on the sphere, chord_dipole = planar dipole (5) at rho = chord; local = Ft(cos g) max(cos g,0)\n")
        fh.write("# alpha' (e^{-k z0} + e^{-k(z0+2zb)})/2. Light-centred graded Gauss-Legendre quadrature, kernels in\n")
        fh.write("# x87 long double; est_rel_err = max over exact/dipole/chord of |base - fine|/fine (two gradings) plus\n")
        fh.write("# the long-double Legendre-sum rounding bound of exact (see README.md). Angles in degrees, lengths mm.\n")
        fh.write("case,sigma_s,sigma_a,eta,radius_mm,angle_deg,exact,dipole,chord_dipole,local,est_rel_err\n")
        for ci, case in enumerate(cases):
            cs = allcs[ci]
            for g in ANGLES:
                vals, loc, err = res[(ci, g)]
                fh.write(",".join([case[0]] + [repr(v) for v in cs.floats] + [repr(float(g))]
                                  + ["%.16e" % v for v in vals] + ["%.16e" % loc, "%.2e" % err]) + "\n")
    log("wrote %s; total %.0f s" % (args.out, elapsed))


def check_sphere_reference(allcs, cases):
    path = os.path.join(HERE, "sphere_reference.csv")
    if not os.path.exists(path):
        log("no sphere_reference.csv; skipping that kernel check")
        return
    rows = {}
    with open(path) as fh:
        for row in csv.DictReader(l for l in fh if not l.startswith("#")):
            rows.setdefault(row["case"], []).append(row)
    for ci, case in enumerate(cases):
        nm = SPHERE_REF_NAME.get(case[0])
        if nm is None or nm not in rows:
            continue
        cs = allcs[ci]
        rr = rows[nm]
        assert float(rr[0]["radius_mm"]) == cs.R0 and float(rr[0]["sigma_a"]) == cs.floats[1]
        s = np.array([float(r["distance_mm"]) for r in rr])
        h = np.sin(0.5 * s / cs.R0) ** 2
        ex, dp, ch = cs.kernels(h)
        exl = cs.kernels(h.astype(np.longdouble))[0]
        worst = 0.0
        worstl = 0.0
        n = 0
        for r, e, el, d in zip(rr, ex, exl, dp):
            ref = float(r["exact"])
            refd = float(r["dipole_sphere"])
            tol = max(1e-12, 2 * cs.round_abs / (4 * math.pi) / ref)
            if tol > 1e-6:
                continue      # far side of the large sphere: float64 series meaningless there
            rel = abs(e / ref - 1)
            assert rel < tol, (case[0], r["distance_mm"], e, ref)
            # long double: the csv has 30 digits; h here is the float64 sin^2(s/2R0)
            refm = mpf(r["exact"])
            rell = abs(float(mpf(np.format_float_scientific(el, unique=True)) / refm - 1))
            toll = max(1e-15, 2 * EPS_LD * cs.round_abs_per_eps / (4 * math.pi) / ref)
            assert rell < toll, (case[0], r["distance_mm"], el, ref, rell)
            assert abs(d / refd - 1) < 1e-13, (case[0], r["distance_mm"], d, refd)
            worst = max(worst, rel)
            worstl = max(worstl, rell)
            n += 1
        log("kernel vs sphere_reference.csv %-18s %d distances, worst rel %.2e (float64), %.2e (long double), "
            "dipole ok" % (case[0], n, worst, worstl))


def mc_compare(path, allcs, cases):
    """Print ring averages of the exact/dipole B over the MC rings vs the MC values."""
    rows = []
    with open(path) as fh:
        for row in csv.DictReader(l for l in fh if not l.startswith("#")):
            rows.append(row)
    mc_case = {"paper_R10": "paper_R10", "skin1_red_R10": "skin1_red_R10"}
    for ci, case in enumerate(cases):
        rr = [r for r in rows if r.get("case", "paper_R10") == mc_case.get(case[0])]
        if not rr:
            continue
        cs = allcs[ci]
        print("# %s: ring-averaged diffusion B/E0 vs Monte Carlo" % case[0])
        print("angle ring_lo ring_hi exact_avg dipole_avg mc mc_stderr mc/exact (mc-exact)/se")
        for r in rr:
            lo, hi = math.radians(float(r["ring_lo_deg"])), math.radians(float(r["ring_hi_deg"]))
            gx, gw = panel_nodes(np.linspace(lo, hi, 4), 6)
            vals = np.array([lit_values(cs, g, QUAD_BASE)[0] for g in gx])
            wsin = gw * np.sin(gx)
            avg = (vals * wsin[:, None]).sum(0) / wsin.sum()
            mc, se = float(r["mc"]), float(r["mc_stderr"])
            print("%5s %5s %5s %.6e %.6e %.6e %.2e %.4f %.1f" % (r["angle_deg"], r["ring_lo_deg"], r["ring_hi_deg"],
                  avg[0], avg[1], mc, se, mc / avg[0] if avg[0] > 0 else float("nan"),
                  (mc - avg[0]) / se if se > 0 else float("nan")))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
