#!/usr/bin/python3
"""Independent reference values for the sphere under an environment (issue #22;
core/lighting/environment_response.h).

Run from the repository root with Debian's python3 and python3-mpmath:

    /usr/bin/python3 tests/data/make_environment_reference.py

It writes tests/data/environment_reference.csv (--no-write: print only).  Only mpmath;
nothing is shared with the C++.

  uniform  pi Tbar(eta), Tbar = 2 int_0^1 T(mu) mu dmu the cosine-weighted mean of the
           unpolarised Fresnel transmittance from air into eta (s and p amplitudes,
           Snell's cosine inside): under radiance 1 from every direction, the power
           entering a unit area of surface.  At sigma_a = 0 every model that conserves
           energy returns it all, so the sphere's exitance is pi Tbar at every normal.
"""
import sys
import time
from mpmath import mp, mpf, quad, sqrt, pi

mp.dps = 30


def transmittance(eta, mu):
    sin_t = sqrt(1 - mu * mu) / eta
    cos_t = sqrt(1 - sin_t * sin_t)
    rs = ((mu - eta * cos_t) / (mu + eta * cos_t)) ** 2
    rp = ((eta * mu - cos_t) / (eta * mu + cos_t)) ** 2
    return 1 - (rs + rp) / 2


def main():
    start = time.time()
    rows = []
    for eta in ["1.0", "1.3", "1.4", "1.5", "2.0"]:
        e = mpf(eta)
        value = pi * 2 * quad(lambda m: transmittance(e, m) * m, [0, 1])
        rows.append(("uniform", eta, mp.nstr(value, 20)))
    out = ["# Independent reference for the sphere under an environment (issue #22)",
           "# command: /usr/bin/python3 tests/data/make_environment_reference.py",
           "# mpmath %s, %d digits, %.1f s" % (mp.__version__ if hasattr(mp, "__version__")
                                               else __import__("mpmath").__version__,
                                               mp.dps, time.time() - start),
           "# uniform: pi Tbar(eta), the exitance of a sphere at sigma_a = 0 under radiance 1",
           "kind,eta,value"]
    out += [",".join(r) for r in rows]
    text = "\n".join(out) + "\n"
    if "--no-write" in sys.argv:
        print(text, end="")
    else:
        open("tests/data/environment_reference.csv", "w").write(text)


if __name__ == "__main__":
    main()
