"""sss_sphere against the sss-explorer command line: the same numbers bit for bit, the same
metadata, the same validation; Ctrl+C and the GIL.

Run with PYTHONPATH=build/python and SSS_EXPLORER=build/bin/sss-explorer (CTest sets both).
"""
import math
import os
import pathlib
import re
import shlex
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import sss_sphere

EXPLORER = os.environ.get("SSS_EXPLORER") or str(
    pathlib.Path(sss_sphere.__file__).resolve().parents[1] / "bin" / "sss-explorer")


def text(value):
    """A value as the module writes it: floats in their shortest form without ".0"."""
    if isinstance(value, float):
        s = repr(float(value))
        return s[:-2] if s.endswith(".0") else s
    return str(value)


def argv(**kwargs):
    """The command line for keyword arguments, as the module builds it."""
    out = []
    for name, value in kwargs.items():
        if isinstance(value, bool):  # a flag of the command line
            out += ["--" + name.replace("_", "-")] if value else []
            continue
        if isinstance(value, (list, tuple, np.ndarray)):
            value = ",".join(text(v) for v in value)
        out += ["--" + name.replace("_", "-"), text(value)]
    return out


def run_cli(command, **kwargs):
    """Runs sss-explorer; returns (the '#' lines, the columns: float arrays, exact_status as str)."""
    done = subprocess.run([EXPLORER, command, *argv(**kwargs)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    meta = [l for l in lines if l.startswith("#")]
    body = [l.split(",") for l in lines if not l.startswith("#")]
    header, rows = body[0], body[1:]
    columns = {}
    for k, name in enumerate(header):
        cells = [r[k] for r in rows]
        if name == "exact_status":
            columns[name] = np.array(cells, dtype=str)
        else:  # mc leaves a cell empty where there is no sphere solution
            columns[name] = np.array([float(c) if c else math.nan for c in cells])
    return meta, columns


def cli_error(command, **kwargs):
    done = subprocess.run([EXPLORER, command, *argv(**kwargs)], capture_output=True, text=True)
    assert done.returncode == 2 and done.stdout == ""
    return done.stderr.strip()


def assert_same_columns(module, cli):
    """Bit-for-bit equality (the CSV's numbers are the shortest text of each double)."""
    assert [k for k in module if k != "meta"] == list(cli)
    for name, expected in cli.items():
        got = module[name]
        if name == "exact_status":
            assert got.tolist() == expected.tolist()
            continue
        assert got.dtype == np.float64
        assert np.array_equal(got, expected, equal_nan=True), name


PROFILE = dict(material="Skin1", radius=10, samples=64, max_distance=20, models="all")


def test_profile_matches_the_command_line():
    res = sss_sphere.profile(**PROFILE)
    meta, columns = run_cli("profile", **PROFILE)
    assert_same_columns(res, columns)
    assert res["meta"]["lines"] == meta
    assert len(res["exact"]) == 64


def test_a_long_profile_matches_row_for_row():
    # 20,001 rows: the CSV is formatted in blocks of 512 rows on several threads, 16 in flight
    # (viewer/cli/command_tables.cpp); every row must come out once, in order.
    kw = dict(material="Skin1", channel="g", radius=3, samples=20001, max_distance=9)
    res = sss_sphere.profile(**kw)
    meta, columns = run_cli("profile", **kw)
    assert_same_columns(res, columns)
    assert len(columns["distance_mm"]) == 20001 and np.all(np.diff(columns["distance_mm"]) > 0)


def test_profile_beam_robin_from_a_numpy_array():
    kw = dict(sigma_s=1.0, sigma_a=0.01, radius=5, distances=np.array([0.5, 1, 2, 3.25]),
              source="beam", boundary="robin", models=["pbd", "burley"], tolerance=1e-09)
    res = sss_sphere.profile(**kw)
    meta, columns = run_cli("profile", **kw)
    assert_same_columns(res, columns)
    assert res["meta"]["lines"] == meta
    assert res["meta"]["model"]["text"].startswith("model: beam/robin")
    # a list, a tuple and the comma-joined text give the same call
    for distances in ([0.5, 1, 2, 3.25], (0.5, 1, 2, 3.25), "0.5,1,2,3.25"):
        again = sss_sphere.profile(**dict(kw, distances=distances))
        assert np.array_equal(again["exact"], res["exact"])


def test_issue21_options_g_single_scattering_and_diffusion():
    kw = dict(sigma_s=1.0, sigma_a=0.01, radius=10, distances=[0.5, 2, 6], g=0.8,
              source="beam", boundary="robin", single_scattering=True, diffusion="grosjean")
    res = sss_sphere.profile(**kw)
    meta, columns = run_cli("profile", **kw)
    assert_same_columns(res, columns)
    assert res["meta"]["model"]["text"].startswith("model: beam/robin/grosjean+ss")
    # False leaves the flag out; anything but a bool is refused.
    plain = sss_sphere.profile(**dict(kw, single_scattering=False))
    # At g = 0.8 (sigma_t = 5 mm^-1) the term is e^-10 of the profile by 2 mm: only the
    # first row changes visibly; none goes down.
    assert plain["exact"][0] < res["exact"][0]
    assert np.all(plain["exact"] <= res["exact"])
    with pytest.raises(TypeError, match="single_scattering takes True or False"):
        sss_sphere.profile(**dict(kw, single_scattering=1))
    assert "single_scattering" in sss_sphere.profile.__doc__


def test_profile_half_space_and_none_leaves_an_option_out():
    kw = dict(material="Skin1", channel="g", radius=math.inf, samples=16, max_distance=5)
    res = sss_sphere.profile(**kw, eta=None)
    _, columns = run_cli("profile", **kw)
    assert_same_columns(res, columns)
    assert res["meta"]["medium"]["radius"] == math.inf


def test_profile_below_error_statuses():
    kw = dict(sigma_s=2, sigma_a=0.5, radius=30, samples=8, max_distance=94)
    res = sss_sphere.profile(**kw)
    _, columns = run_cli("profile", **kw)
    assert_same_columns(res, columns)
    assert res["exact_status"].dtype.kind == "U"
    assert 0 < res["meta"]["below_error"]["count"] < 8  # both words occur


def test_lit_matches_the_command_line():
    kw = dict(material="Skin1", radius=10, samples=7, models="pbd")
    res = sss_sphere.lit(**kw)
    meta, columns = run_cli("lit", **kw)
    assert_same_columns(res, columns)
    assert res["meta"]["lines"] == meta


def test_lit_robin_at_listed_angles():
    kw = dict(sigma_s=2, sigma_a=0.05, radius=3, angles=[0, 45, 90, 135, 180], boundary="robin",
              models="directional-dipole")
    res = sss_sphere.lit(**kw)
    _, columns = run_cli("lit", **kw)
    assert_same_columns(res, columns)


@pytest.mark.parametrize("kw", [
    dict(sigma_s=1, sigma_a=0.01, radius=5, photons=20000, samples=10, max_distance=10,
         models="all", seed=3),
    dict(sigma_s=1, sigma_a=0.01, radius=5, photons=20000, light="directional", samples=7,
         seed=3),
    dict(sigma_s=1, sigma_a=0.01, radius=0.5, photons=2000, samples=4, max_distance=1,
         models="burley"),  # no sphere solution: empty cells, NaN
])
def test_mc_matches_the_command_line(kw):
    res = sss_sphere.mc(**kw)
    meta, columns = run_cli("mc", **kw)
    assert_same_columns(res, columns)
    timing = [i for i, l in enumerate(meta) if l.startswith("# cpu: ")]
    assert len(timing) == 1  # the run's duration differs from run to run
    del meta[timing[0]]
    assert [l for l in res["meta"]["lines"] if not l.startswith("# cpu: ")] == meta


def test_meta():
    res = sss_sphere.profile(**PROFILE)
    m = res["meta"]
    assert m["medium"]["sigma_s"] == 0.74 and m["medium"]["sigma_a"] == 0.032
    assert m["medium"]["eta"] == 1.3 and m["medium"]["radius"] == 10
    assert m["medium"]["text"].startswith("medium: sigma_s=0.74 mm^-1")
    derived = next(l for l in m["lines"] if l.startswith("# derived:"))
    assert "z0=%s mm" % repr(m["derived"]["z0"]) in derived
    assert m["series"]["converged"] == "yes" and m["series"]["terms"] > 0
    assert m["below_error"]["count"] == np.count_nonzero(res["exact_status"] == "below_error")
    assert m["below_error"]["total"] == 64
    assert "column burley" in m and m["log"] == ""
    assert m["command"]["text"] == "command: sss-explorer profile " + shlex.join(argv(**PROFILE))

    mc = sss_sphere.mc(sigma_s=1, sigma_a=0.01, radius=5, photons=5000, samples=4,
                       max_distance=8, seed=9)["meta"]
    assert mc["parameters"]["photons"] == 5000 and mc["parameters"]["seed"] == 9
    assert mc["parameters"]["sigma_s'"] == 1
    r = mc["reflected"]
    assert mc["reflected"]["text"] == "total diffuse reflectance (fraction of incident power) = %.6g +- %.2g" % (
        r["value"], r["stderr"])
    assert mc["timing"]["seconds"] > 0


def test_the_command_line_in_meta_regenerates_the_csv():
    res = sss_sphere.profile(sigma_s=1.5, sigma_a=1e-05, radius=2.25, distances=[0, 0.1, 1e-3])
    command = shlex.split(res["meta"]["command"]["text"])[2:]  # after "command: sss-explorer"
    out = subprocess.run([EXPLORER, *command], capture_output=True, text=True, check=True).stdout
    rows = [l.split(",") for l in out.splitlines() if not l.startswith("#")][1:]
    assert [float(r[1]) for r in rows] == res["exact"].tolist()


def opencl_fp64():
    done = subprocess.run([EXPLORER, "devices"], capture_output=True, text=True)
    return done.returncode == 0 and any(r.split(",")[5] == "yes" for r in done.stdout.splitlines()[1:])


@pytest.mark.skipif(not opencl_fp64(), reason="no OpenCL device with fp64")
def test_opencl_matches_the_command_line():
    kw = dict(material="Skin1", radius=10, samples=16, max_distance=20, backend="opencl")
    res = sss_sphere.profile(**kw)
    meta, columns = run_cli("profile", **kw)
    assert_same_columns(res, columns)
    assert res["meta"]["lines"] == meta and "opencl" in res["meta"]["series"]["text"]
    kw = dict(sigma_s=1, sigma_a=0.01, radius=5, photons=4000, samples=4, max_distance=8,
              backend="opencl", seed=5)
    res = sss_sphere.mc(**kw)
    meta, columns = run_cli("mc", **kw)
    assert_same_columns(res, columns)
    assert res["meta"]["timing"]["text"].startswith("opencl: ")


def test_opencl_fallback_warns_and_runs_on_the_cpu():
    kw = dict(material="Skin1", radius=10, samples=8, max_distance=20)
    with pytest.warns(RuntimeWarning, match="OpenCL unavailable"):
        res = sss_sphere.profile(**kw, backend="opencl", device=999)  # no such device
    assert np.array_equal(res["exact"], sss_sphere.profile(**kw)["exact"])
    assert "OpenCL unavailable" in res["meta"]["log"]
    with pytest.warns(RuntimeWarning, match="OpenCL unavailable"):
        sss_sphere.mc(sigma_s=1, sigma_a=0.01, radius=5, photons=100, samples=2, max_distance=1,
                      backend="opencl", device=999)


# The command line's message (after "sss-explorer COMMAND: ") with its --options as keywords.
def as_keywords(message):
    return re.sub(r"--([a-z][a-z-]*)", lambda m: m.group(1).replace("-", "_"),
                  message.split(": ", 1)[1])


@pytest.mark.parametrize("command,kw,words", [
    ("profile", dict(sigma_s=-1, sigma_a=0.01, radius=10, samples=8, max_distance=5),
     ["sigma_s = -1", "[0.01, 100"]),
    ("profile", dict(sigma_s=1, sigma_a=0, radius=0.5, samples=8, max_distance=1),
     ["radius = 0.5 mm", "[1.01"]),
    ("profile", dict(sigma_s=1, sigma_a=0.01, radius=5, samples=8, max_distance=40),
     ["max_distance", "40 mm", "(0, 15.7"]),
    ("profile", dict(material="Skin9", radius=10, samples=8, max_distance=5),
     ["material", "'Skin9'", "known: Apple"]),
    ("profile", dict(material="Skin1", radius=10, samples=1, max_distance=5),
     ["samples = 1", "[2, 1000000]"]),
    ("profile", dict(material="Skin1", radius=10, samples=2.5, max_distance=5),
     ["samples", "'2.5' is not an integer"]),
    ("profile", dict(material="Skin1", radius=10, samples=8), ["samples and max_distance"]),
    ("profile", dict(material="Skin1", radius=10, distances=[1, math.nan]),
     ["distances", "'nan' is not a number"]),
    ("lit", dict(material="Skin1", radius=10, angles=[0, 200]), ["angle = 200", "[0, 180"]),
    ("mc", dict(sigma_s=1, sigma_a=0.01, radius=5, photons=0.5, samples=4, max_distance=8),
     ["photons = 0.5", "[1, 1e12]"]),
    ("mc", dict(sigma_s=1, sigma_a=0.01, radius=5, photons=100, light="sideways", samples=4),
     ["light", "'sideways'", "pencil, directional"]),
])
def test_invalid_input_raises_value_error_like_the_command_line(command, kw, words):
    with pytest.raises(ValueError) as raised:
        getattr(sss_sphere, command)(**kw)
    message = str(raised.value)
    for word in words:
        assert word in message
    # the same check and message as the command line's, options named as keywords
    expected = as_keywords(cli_error(command, **kw))
    assert message == command + "(): " + expected, (message, expected)


def test_parameter_error_attributes():
    with pytest.raises(sss_sphere.ParameterError) as raised:
        sss_sphere.profile(sigma_s=-1.5, sigma_a=0.01, radius=10, distances=[1])
    assert raised.value.parameter == "sigma_s" and raised.value.value == -1.5
    assert raised.value.valid_range.startswith("[0.01, 100")


def test_unknown_keywords_and_bad_types_raise_type_error():
    with pytest.raises(TypeError, match="unexpected keyword argument 'sigma_t'"):
        sss_sphere.profile(sigma_t=1, sigma_a=0.01, radius=10, distances=[1])
    with pytest.raises(TypeError, match="'help'"):
        sss_sphere.lit(help=True)
    with pytest.raises(TypeError, match="bool"):
        sss_sphere.mc(sigma_s=True, sigma_a=0.01, radius=5, photons=10, samples=2, max_distance=1)
    with pytest.raises(TypeError, match="one-dimensional"):
        sss_sphere.profile(sigma_s=1, sigma_a=0.01, radius=10, distances=np.ones((2, 2)))
    with pytest.raises(TypeError):
        sss_sphere.profile(1.0)


def test_docstrings_carry_the_manual():
    assert "numpy" in sss_sphere.__doc__
    for name in ("profile", "lit", "mc"):
        doc = getattr(sss_sphere, name).__doc__
        assert "sss-explorer %s - " % name in doc and "SYNOPSIS" in doc and "KeyboardInterrupt" in doc


LONG_MC = "dict(sigma_s=1, sigma_a=0.001, radius=50, photons=1e11, samples=10, max_distance=10)"


def test_ctrl_c_interrupts_mc():
    child = subprocess.Popen(
        [sys.executable, "-c",
         "import sss_sphere, sys\n"
         "print('ready', flush=True)\n"
         "try:\n"
         "    sss_sphere.mc(**%s)\n"
         "except KeyboardInterrupt:\n"
         "    print('interrupted', flush=True)\n"
         "    sys.exit(0)\n"
         "sys.exit(3)\n" % LONG_MC],
        stdout=subprocess.PIPE, text=True, env=dict(os.environ))
    try:
        assert child.stdout.readline().strip() == "ready"
        time.sleep(0.5)
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        out, _ = child.communicate(timeout=30)
        took = time.monotonic() - sent
    finally:
        child.kill()
        child.wait()
    assert child.returncode == 0 and out.strip() == "interrupted"
    # 50 ms polling plus a chunk of 4096 photons per thread and the interpreter's exit;
    # 2 s leaves room for a loaded machine.
    assert took < 2.0, took


# Long computations with small results: converting a large one lets threads switch anyway.
# Each must take well over 0.2 s on a fast machine (10^6 photons: ~0.5 s on a 2-core EPYC
# VM, where 3e5 took 0.15 s and the check could not tell; the profile at R0 = 4000 mm took
# 0.198 s there in one CI run, so it is now at 10^4 mm, 2.5× the terms).
@pytest.mark.parametrize("command,kw", [
    ("mc", dict(sigma_s=1, sigma_a=0.01, radius=5, photons=1000000, samples=10, max_distance=10)),
    ("profile", dict(sigma_s=100, sigma_a=0, radius=10000, distances=[1, 10])),  # 7.5e6 terms
])
def test_the_gil_is_released(command, kw):
    ticks, stop = [0], threading.Event()

    def count():
        while not stop.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    try:
        time.sleep(0.05)
        before, start = ticks[0], time.monotonic()
        getattr(sss_sphere, command)(**kw)
        took, during = time.monotonic() - start, ticks[0] - before
    finally:
        stop.set()
        counter.join()
    assert took > 0.2, "the call must be long enough to tell"
    # held throughout, the GIL would let the counter tick at most once
    assert during >= 5, (during, took)


def test_concurrent_calls_give_the_sequential_results():
    calls = [("profile", dict(PROFILE, radius=r)) for r in (7, 10, 20)] + [
        ("lit", dict(material="Skin1", radius=10, samples=7)),
        ("mc", dict(sigma_s=1, sigma_a=0.01, radius=5, photons=20000, samples=10, max_distance=10))]
    expected = [getattr(sss_sphere, c)(**kw) for c, kw in calls]
    got = [None] * len(calls)

    def work(i):
        got[i] = getattr(sss_sphere, calls[i][0])(**calls[i][1])

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(calls))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for e, g in zip(expected, got):
        for name in e:
            if name == "exact_status":
                assert e[name].tolist() == g[name].tolist()
            elif name != "meta":
                # mc too: its chunks are merged in photon order, whatever the threads did
                assert np.array_equal(e[name], g[name], equal_nan=True), name


def test_curvature_table_matches_the_command_line_file(tmp_path):
    # Issue #23: the module's columns are the CSV curvature-table writes, number for number.
    res = sss_sphere.curvature_table(material="Skin1", model="best", distances=8, curvatures=5)
    out = tmp_path / "c.csv"
    subprocess.run([EXPLORER, "curvature-table", "--material", "Skin1", "--model", "best",
                    "--distances", "8", "--curvatures", "5", "--out", str(out)], check=True,
                   capture_output=True)
    rows = [line.split(",") for line in out.read_text().splitlines()
            if line and not line.startswith("#")]
    assert rows[0] == ["kappa_per_mm", "distance_mm", "r", "g", "b"]
    body = np.array([[float(x) for x in r] for r in rows[1:]])
    assert len(res["r"]) == 40
    for k, name in enumerate(["kappa_per_mm", "distance_mm", "r", "g", "b"]):
        # The CSV prints the shortest round-trip text of each double: the same doubles.
        assert np.array_equal(res[name], body[:, k])
    assert np.all(res["r"][res["kappa_per_mm"] == 0] == 1.0)  # C = 1 on the flat surface
    with pytest.raises(sss_sphere.ParameterError, match="max-curvature"):
        sss_sphere.curvature_table(material="Skin1", max_curvature=10)
