#!/usr/bin/python3
"""Independent photon Monte Carlo of a sphere under a distant collimated light
(issue #11): the exitance B(gamma)/E0 averaged over rings of the exit point's
angle gamma from the light direction.

Run with Debian's python3 and python3-numpy (tested with numpy 1.24.2):

    /usr/bin/python3 tests/data/make_lit_mc_reference.py

It writes tests/data/lit_mc_reference.csv (see README.md in this directory).
Shares no code with the C++ Monte Carlo.

Physical setup: sphere of radius R0 centred at the origin, refractive index
eta inside, 1 outside; light travels along -z.  Photons start at uniform points
of the projected disk of radius R0, hit the sphere at z = sqrt(R0^2 - x^2 - y^2)
and are Fresnel-reflected (unpolarised, sampled: probability Fr) or refracted
(Snell).  Inside: exponential free paths with sigma_t = sigma_s + sigma_a,
isotropic scattering (g = 0, so sigma_s = sigma_s'), absorption by weight
(w *= sigma_s/sigma_t at every interaction), Russian roulette below w = 1e-4
(survival probability 0.1).  At the boundary: total internal reflection beyond
the critical angle, otherwise internal Fresnel reflection with probability
Fr(eta -> 1) (sampled), else the photon leaves and its weight is tallied at the
exit point's gamma (angle between the outward normal and +z).

Exitance per unit irradiance in a ring [g1, g2]:
    (exit weight in ring) / (2 pi R0^2 (cos g1 - cos g2)) * (pi R0^2 / N).
Standard errors from independent batches (numpy default_rng streams spawned
from one SeedSequence).
"""

import argparse
import datetime
import math
import multiprocessing
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
T_START = time.time()

# name, sigma_s (= sigma_s', g = 0), sigma_a, eta, R0, photons per batch, batches
CASES = [
    ("paper_R10", 1.0, 0.01, 1.3, 10.0),
    ("skin1_red_R10", 0.74, 0.032, 1.3, 10.0),
]
RING_CENTRES = list(range(0, 181, 10))
RING_HALF = 3.0
W_ROULETTE = 1e-4
P_SURVIVE = 0.1


def log(msg):
    sys.stderr.write("[%7.1fs] %s\n" % (time.time() - T_START, msg))
    sys.stderr.flush()


def rings():
    return [(a, max(0.0, a - RING_HALF), min(180.0, a + RING_HALF)) for a in RING_CENTRES]


def fresnel_in(mu, eta):
    """Unpolarised reflectance from air into eta at incidence cosine mu."""
    ct = np.sqrt(1 - (1 - mu * mu) / (eta * eta))
    rs = (mu - eta * ct) / (mu + eta * ct)
    rp = (eta * mu - ct) / (eta * mu + ct)
    return 0.5 * (rs * rs + rp * rp)


def fresnel_out(ci, eta):
    """Unpolarised reflectance from eta into air at incidence cosine ci (1 beyond the
    critical angle)."""
    st2 = eta * eta * (1 - ci * ci)
    tir = st2 >= 1
    ct = np.sqrt(np.maximum(0.0, 1 - st2))
    rs = (eta * ci - ct) / (eta * ci + ct)
    rp = (ci - eta * ct) / (ci + eta * ct)
    return np.where(tir, 1.0, 0.5 * (rs * rs + rp * rp))


def isotropic(rng, n):
    cz = 2 * rng.random(n) - 1
    ph = 2 * math.pi * rng.random(n)
    sz = np.sqrt(np.maximum(0.0, 1 - cz * cz))
    return np.stack([sz * np.cos(ph), sz * np.sin(ph), cz], axis=1)


def run_batch(args):
    """One batch of N photons; returns the tallies."""
    name, ss, sa, eta, R0, N, seedseq = args[:7]
    disk = args[7] if len(args) > 7 else R0     # start-disk radius (validation runs only)
    rng = np.random.default_rng(seedseq)
    st = ss + sa
    alb = ss / st
    edges = rings()
    t0 = time.time()
    # entry
    r = disk * np.sqrt(rng.random(N))
    ph = 2 * math.pi * rng.random(N)
    x = r * np.cos(ph)
    y = r * np.sin(ph)
    z = np.sqrt(np.maximum(0.0, R0 * R0 - r * r))
    mu = z / R0
    spec = rng.random(N) < fresnel_in(mu, eta)
    n_spec = int(np.count_nonzero(spec))
    keep = ~spec
    p = np.stack([x[keep], y[keep], z[keep]], axis=1)
    mu = mu[keep]
    nrm = p / R0
    ct = np.sqrt(1 - (1 - mu * mu) / (eta * eta))
    # refracted direction t = d/eta + (mu/eta - cos_t) n, d = (0, 0, -1)
    d = (mu / eta - ct)[:, None] * nrm
    d[:, 2] -= 1 / eta
    d /= np.linalg.norm(d, axis=1)[:, None]
    w = np.ones(len(p))
    ring_w = np.zeros(len(edges))
    exit_w = 0.0
    absorbed = 0.0
    roulette_net = 0.0     # weight added by roulette survivors minus weight killed (mean 0)
    steps = 0
    events = 0
    while len(w):
        n = len(w)
        events += n
        s = -np.log1p(-rng.random(n)) / st
        b = np.einsum("ij,ij->i", p, d)
        c = np.einsum("ij,ij->i", p, p) - R0 * R0
        sb = -b + np.sqrt(np.maximum(0.0, b * b - c))
        hit = s >= sb
        inn = ~hit
        alive = np.ones(n, dtype=bool)
        # --- interactions inside ---
        ii = np.nonzero(inn)[0]
        if len(ii):
            steps += len(ii)
            p[ii] += s[ii, None] * d[ii]
            wi = w[ii]
            absorbed += float(np.sum(wi)) * (1 - alb)
            wi = wi * alb
            d[ii] = isotropic(rng, len(ii))
            low = wi < W_ROULETTE
            if np.any(low):
                jl = np.nonzero(low)[0]
                surv = rng.random(len(jl)) < P_SURVIVE
                roulette_net += float(np.sum(wi[jl][surv])) * (1 / P_SURVIVE - 1) - float(np.sum(wi[jl][~surv]))
                wi[jl[surv]] /= P_SURVIVE
                wi[jl[~surv]] = 0.0
                alive[ii[jl[~surv]]] = False
            w[ii] = wi
        # --- boundary ---
        ih = np.nonzero(hit)[0]
        if len(ih):
            ph_ = p[ih] + sb[ih, None] * d[ih]
            ph_ *= (R0 / np.linalg.norm(ph_, axis=1))[:, None]
            nh = ph_ / R0
            dh = d[ih]
            ci = np.einsum("ij,ij->i", dh, nh)
            ci = np.clip(ci, 0.0, 1.0)
            refl = rng.random(len(ih)) < fresnel_out(ci, eta)
            # reflected: mirror about the tangent plane
            jr = np.nonzero(refl)[0]
            dh[jr] -= (2 * ci[jr])[:, None] * nh[jr]
            d[ih] = dh
            p[ih] = ph_
            # exits
            je = np.nonzero(~refl)[0]
            if len(je):
                we = w[ih[je]]
                gam = np.degrees(np.arccos(np.clip(nh[je, 2], -1.0, 1.0)))
                exit_w += float(np.sum(we))
                for k, (a, lo, hi) in enumerate(edges):
                    sel = (gam >= lo) & (gam <= hi)
                    ring_w[k] += float(np.sum(we[sel]))
                alive[ih[je]] = False
        if not np.all(alive):
            p = p[alive]
            d = d[alive]
            w = w[alive]
    return dict(N=N, n_spec=n_spec, ring_w=ring_w, exit_w=exit_w, absorbed=absorbed,
                roulette_net=roulette_net, steps=steps, events=events, time=time.time() - t0)


def spec_exact(eta):
    """Int_0^1 2 mu Fr(mu) dmu by composite Gauss-Legendre (converged to 1e-15)."""
    xg, wg = np.polynomial.legendre.leggauss(40)
    br = np.linspace(0.0, 1.0, 21)
    tot = 0.0
    for a, b in zip(br[:-1], br[1:]):
        m = 0.5 * (a + b) + 0.5 * (b - a) * xg
        tot += 0.5 * (b - a) * np.sum(wg * 2 * m * fresnel_in(m, eta))
    return tot


def validate_halfspace(N, seed, procs):
    """Total diffuse reflectance (specular excluded) of a locally flat sphere under near-normal
    incidence vs the radiative-transport half-space reference."""
    import csv
    ref = {}
    with open(os.path.join(HERE, "halfspace_reference.csv")) as fh:
        for row in csv.DictReader(l for l in fh if not l.startswith("#")):
            ref[(float(row["albedo"]), float(row["eta"]))] = float(row["total_diffuse_reflectance"])
    R0 = 1e4
    seqs = np.random.SeedSequence(seed + 7).spawn(4)
    for (alb, eta), sq in zip([(0.9, 1.33), (0.99, 1.33), (0.9, 1.0), (0.99, 1.0)], seqs):
        nb = 10
        jobs = [("val", alb, 1 - alb, eta, R0, N // nb, q, 1.0) for q in sq.spawn(nb)]
        pool = multiprocessing.Pool(procs) if procs > 1 else None
        res = list(pool.map(run_batch, jobs) if pool else map(run_batch, jobs))
        if pool:
            pool.close()
            pool.join()
        m, se = mean_se([r["exit_w"] / r["N"] for r in res])
        want = ref[(alb, eta)]
        log("half-space check albedo %g eta %g: MC R_d %.5f +- %.5f, transport theory %.5f, diff %.1f sigma"
            % (alb, eta, m, se, want, (m - want) / se))
        assert abs(m - want) < 4 * se + 1e-3 * want


def mean_se(v):
    v = np.asarray(v, dtype=float)
    return float(v.mean()), float(v.std(ddof=1) / math.sqrt(len(v)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--photons", type=str, default="paper_R10:20000000,skin1_red_R10:10000000",
                    help="case:photons list")
    ap.add_argument("--batches", type=int, default=20)
    ap.add_argument("--chunk", type=int, default=250000,
                    help="photons per vectorised sub-run (a batch is several sub-runs)")
    ap.add_argument("--seed", type=int, default=1011)
    ap.add_argument("--procs", type=int, default=1)
    ap.add_argument("--out", default=os.path.join(HERE, "lit_mc_reference.csv"))
    ap.add_argument("--no-write", action="store_true")
    ap.add_argument("--validate-halfspace", type=int, default=0, metavar="N",
                    help="validation only: N photons per check, normal incidence on a small disk of a "
                         "R0 = 1e4 mm sphere, vs tests/data/halfspace_reference.csv; writes nothing")
    args = ap.parse_args()
    if args.validate_halfspace:
        validate_halfspace(args.validate_halfspace, args.seed, args.procs)
        return

    want = dict((kv.split(":")[0], int(float(kv.split(":")[1]))) for kv in args.photons.split(","))
    cases = [c for c in CASES if c[0] in want]
    log("numpy %s, cases %s, %d batches, seed %d, %d procs"
        % (np.__version__, want, args.batches, args.seed, args.procs))
    pool = multiprocessing.Pool(args.procs) if args.procs > 1 else None
    results = {}
    root = np.random.SeedSequence(args.seed)
    case_seqs = root.spawn(len(CASES))
    for case in cases:
        name, ss, sa, eta, R0 = case
        ntot = want[name]
        per_batch = ntot // args.batches
        nsub = max(1, int(math.ceil(per_batch / args.chunk)))
        sub = [per_batch // nsub + (1 if j < per_batch % nsub else 0) for j in range(nsub)]
        bseqs = case_seqs[CASES.index(case)].spawn(args.batches)
        jobs = []
        for bi, bs in enumerate(bseqs):
            for j, ss_ in enumerate(bs.spawn(nsub)):
                jobs.append((bi, (name, ss, sa, eta, R0, sub[j], ss_)))
        t0 = time.time()
        batch = [None] * args.batches
        it = (pool.imap(run_batch, [j[1] for j in jobs]) if pool else map(run_batch, [j[1] for j in jobs]))
        done = 0
        for (bi, _), r in zip(jobs, it):
            if batch[bi] is None:
                batch[bi] = r
            else:
                acc = batch[bi]
                for key in ("N", "n_spec", "exit_w", "absorbed", "roulette_net", "steps", "events", "time"):
                    acc[key] += r[key]
                acc["ring_w"] = acc["ring_w"] + r["ring_w"]
            done += 1
            if done % nsub == 0:
                b = batch[bi]
                log("%s batch %d/%d: N=%d spec %.6f diffuse %.6f absorbed %.6f, %.1f interactions/photon, %.0f s"
                    % (name, bi + 1, args.batches, b["N"], b["n_spec"] / b["N"], b["exit_w"] / b["N"],
                       b["absorbed"] / b["N"], b["steps"] / b["N"], time.time() - t0))
        results[name] = (case, batch, time.time() - t0)

    # ---- summaries and checks ----
    out_rows = []
    hdr = []
    for name in [c[0] for c in cases]:
        case, batch, dt = results[name]
        _, ss, sa, eta, R0 = case
        N = sum(b["N"] for b in batch)
        spec = mean_se([b["n_spec"] / b["N"] for b in batch])
        diff = mean_se([b["exit_w"] / b["N"] for b in batch])
        absb = mean_se([b["absorbed"] / b["N"] for b in batch])
        tot = mean_se([(b["n_spec"] + b["exit_w"]) / b["N"] for b in batch])
        bal = mean_se([(b["n_spec"] + b["exit_w"] + b["absorbed"]) / b["N"] for b in batch])
        inter = sum(b["steps"] for b in batch) / N
        se_exact = spec_exact(eta)
        log("%s: N=%d in %.0f s; specular %.6f +- %.6f (exact %.6f); diffuse %.6f +- %.6f; "
            "absorbed %.6f +- %.6f; spec+diffuse+absorbed = %.6f +- %.6f; %.1f interactions/photon"
            % (name, N, dt, spec[0], spec[1], se_exact, diff[0], diff[1], absb[0], absb[1],
               bal[0], bal[1], inter))
        assert abs(spec[0] - se_exact) < 5 * spec[1] + 1e-12, "specular fraction off"
        assert abs(bal[0] - 1) < 5 * bal[1] + 1e-12, "energy balance off"
        hdr.append("# %s: sigma_s=%r (isotropic, g=0) sigma_a=%r eta=%r R0=%r mm; N=%d photons in %d batches, "
                   "%.1f interactions/photon, %.0f s"
                   % (name, ss, sa, eta, R0, N, len(batch), inter, dt))
        hdr.append("#   fractions of the incident power (mean +- standard error over batches): total reflected "
                   "%.6f +- %.6f, specular %.6f +- %.6f (exact %.6f), diffuse %.6f +- %.6f, absorbed %.6f +- %.6f"
                   % (tot[0], tot[1], spec[0], spec[1], se_exact, diff[0], diff[1], absb[0], absb[1]))
        for k, (a, lo, hi) in enumerate(rings()):
            area = 2 * (math.cos(math.radians(lo)) - math.cos(math.radians(hi)))
            m, se = mean_se([b["ring_w"][k] / b["N"] / area for b in batch])
            out_rows.append((name, a, lo, hi, m, se))
            log("  %s ring %5.1f [%5.1f, %5.1f]: %.6e +- %.2e (%.2f%%)" % (name, a, lo, hi, m, se,
                                                                        100 * se / m if m > 0 else 0))
    if pool:
        pool.close()
        pool.join()
    elapsed = time.time() - T_START
    if args.no_write:
        log("not writing; %.0f s" % elapsed)
        return
    cmd = "/usr/bin/python3 tests/data/make_lit_mc_reference.py" + \
        ("" if len(sys.argv) == 1 else " " + " ".join(sys.argv[1:]))
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    with open(args.out, "w") as fh:
        fh.write("# Photon Monte Carlo: exitance B/E0 of a sphere under a distant collimated light (light along -z),\n")
        fh.write("# averaged over rings [ring_lo_deg, ring_hi_deg] of the exit point's angle gamma from +z.\n")
        fh.write("# mc = (exit weight in ring) / (2 pi R0^2 (cos lo - cos hi)) * (pi R0^2 / N); mc_stderr from batches.\n")
        fh.write("# Sampled Fresnel at entry (specular excluded from mc) and at exit, TIR, isotropic scattering,\n")
        fh.write("# absorption by weight, roulette below %g (survival %g). All orders of scattering (no diffusion).\n"
                 % (W_ROULETTE, P_SURVIVE))
        fh.write("# Generated by: %s   (from the repository root)\n" % cmd)
        fh.write("# numpy %s default_rng (PCG64), SeedSequence(%d) spawned per case/batch/sub-run; Python %s; %s; "
                 "run time %.0f s\n" % (np.__version__, args.seed, sys.version.split()[0], stamp, elapsed))
        for h in hdr:
            fh.write(h + "\n")
        fh.write("case,angle_deg,ring_lo_deg,ring_hi_deg,mc,mc_stderr\n")
        for name, a, lo, hi, m, se in out_rows:
            fh.write("%s,%r,%r,%r,%.16e,%.6e\n" % (name, float(a), float(lo), float(hi), m, se))
    log("wrote %s; total %.0f s" % (args.out, elapsed))


if __name__ == "__main__":
    main()
