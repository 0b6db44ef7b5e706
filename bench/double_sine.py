"""What the double build would gain, and lose, with a sine and cosine of its own.

    .venv/bin/python bench/double_sine.py [--rates HZ,HZ]

The double build calls libm's ``sin`` and ``cos`` (gcc pairs them into one
``sincos``), a large share of ``sim.simulate``'s time on the host.  The
float build has its own (``generated/float/wmr_float_math.h``).  This bench
builds the double period with its own too: the same scheme in double (one
Cody-Waite reduction in three parts of pi/2, fdlibm's kernel polynomials on
[-pi/4, pi/4], libm beyond 2^20 rad) in every generated Function but the
references, in a copy of generated/double in a temporary folder, and
reports, for the 60 s eight with ASMC (paper preset):

* the largest difference of the own sine and cosine from libm's, on a grid
  of 2 10^6 angles in [-100, 100] rad and 10^5 log-spaced magnitudes (both
  signs) up to twice the own reduction's limit;
* ``sim.simulate`` with libm's and with the own sine, and the plain-Python
  float loop (bench/python_loop.py), timed in turn (five each, medians);
* the instructions (``valgrind --tool=callgrind``) of the C simulator
  (sim/c/, which the sweep runs) on the first 10 s of the eight, sampled at
  the first of ``--rates`` as in a campaign, built from either copy;
* how far the run with the own sine departs from the run with libm's, with
  the controller continuous and sampled at each of ``--rates``: the tests
  compare the compiled period with CasADi's interpreted one (which calls
  libm) to the bit.  The default rates are one inside the sampled loop's
  stability limit (docs/model.md) and one beyond it, where the paper
  preset's run diverges with either sine;
* the same for the recorded realistic campaign (bench/sweep_eight.toml, 40
  worlds, seed 7, every kind, sampled controller, sensor noise, clipping
  voltage) through sim.simulate (``--backend python``): how many of its runs
  keep every number of runs.csv within 1e-12 (relative to max(|value|, 1)).

The references (``wmr_reference_*``) keep libm's sine in both builds, as
CasADi's C of the reference that sim.simulate compiles does.  Both builds
compile into a cache folder of their own, so the user's cache is neither
used nor touched; nothing in the repository is modified.  The own sine, like
the float build's, gives +0 for -0 (libm: -0).
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import ctypes
import io
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import python_loop  # noqa: E402

from wmr_asmc.model import config as configuration  # noqa: E402
from wmr_asmc.cli import main as main_cli  # noqa: E402
from wmr_asmc.model import kinds, names  # noqa: E402
from wmr_asmc.sim import c_simulator, compiled  # noqa: E402
from wmr_asmc.sim import simulate as simulation  # noqa: E402
from wmr_asmc.util.native import shared_library  # noqa: E402

#: The own sine's header, beside the generated C that includes it.
HEADER = "wmr_double_sine.h"
#: The window [s] the tests compare the C simulator with sim.simulate over (2 s runs).
WINDOW = 2.0
#: Largest |x| [rad] of the own reduction: it gives |k| < 2^20, so k times each of the
#: first two (33-bit) parts of pi/2 is exact; the third is the rest, rounded (fdlibm's pio2_2t).
LIMIT = 1048576.0
_SOURCE = r"""
#ifndef WMR_DOUBLE_SINE_H
#define WMR_DOUBLE_SINE_H
#include <math.h>
#include <stdint.h>
static inline double wmr_double_sine_or_cosine(double x, int sine)
{
    double r, z, s, c, hz, w;
    int64_t biased;
    uint64_t quadrant;
    /* 0 beyond the limit, where libm's value is taken: the conversion below
     * stays defined for every double, NaN and infinities included. */
    x = fabs(x) <= @LIMIT@ ? x : 0.0;
    /* k + 2^20, positive, so truncation rounds x 2/pi + 1/2 down; 2^20 is a
     * multiple of 4, so the low two bits are still the quadrant of k. */
    biased = (int64_t)(x * 0.63661977236758138243 + (@LIMIT@ + 0.5));
    r = (double)biased - @LIMIT@;
    r = ((x - r * 1.57079632673412561417e+00) - r * 6.07710050630396597660e-11)
        - r * 2.02226624879595063154e-21;
    quadrant = (uint64_t)biased + (sine ? 0u : 1u);   /* cos x = sin(x + pi/2) */
    z = r * r;
    s = r + r * z * (-1.66666666666666324348e-01 + z * (8.33333333332248946124e-03
        + z * (-1.98412698298579493134e-04 + z * (2.75573137070700676789e-06
        + z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
    hz = 0.5 * z;
    w = 1.0 - hz;
    c = w + (((1.0 - w) - hz) + z * z * (4.16666666666666019037e-02
        + z * (-1.38888888888741095749e-03 + z * (2.48015872894767294178e-05
        + z * (-2.75573143513906633035e-07 + z * (2.08757232129817482790e-09
        + z * -1.13596475577881948265e-11))))));
    s = (quadrant & 1u) ? c : s;
    return (quadrant & 2u) ? -s : s;
}
static inline double wmr_sin(double x)
{
    double value = wmr_double_sine_or_cosine(x, 1);
    return fabs(x) <= @LIMIT@ ? value : sin(x);
}
static inline double wmr_cos(double x)
{
    double value = wmr_double_sine_or_cosine(x, 0);
    return fabs(x) <= @LIMIT@ ? value : cos(x);
}
#endif
""".replace("@LIMIT@", repr(LIMIT))
#: The grid evaluation of :func:`largest_error`, compiled with the header alone.
_GRID = _SOURCE + r"""
int wmr_double_sine_grid(const double *x, int count, double *sine, double *cosine)
{
    int i;
    for (i = 0; i < count; ++i) {
        sine[i] = wmr_sin(x[i]);
        cosine[i] = wmr_cos(x[i]);
    }
    return 0;
}
"""
#: A call of libm's double sine or cosine in CasADi's C.
_CALL = re.compile(r"\b(sin|cos)\(")
#: The line the own header is included after.
_MATH = "#include <math.h>"
#: The CSV columns compared: the pose x [m], y [m], theta [rad].
_POSE = [names.CSV_COLUMNS.index(name) for name in names.POSE]
#: The recorded realistic campaign (tests/test_same_numbers.py runs it too).
CAMPAIGN = Path(__file__).resolve().parent / "sweep_eight.toml"
#: Default controller rates [Hz] of the departures: inside and beyond the stability limit.
RATES = "1000,100"


def own_sine_copy(folder: Path) -> Path:
    """generated/ copied to ``folder``, its double C (but the references)
    calling wmr_sin and wmr_cos."""
    copy = folder / "generated"
    shutil.copytree(compiled.GENERATED, copy)
    (copy / "double" / HEADER).write_text(_SOURCE)
    for path in (copy / "double").glob("*.c"):
        if path.name.startswith("wmr_reference_"):
            continue
        text = path.read_text()
        if _CALL.search(text):
            text = _CALL.sub(lambda m: f"wmr_{m.group(1)}(", text)
            path.write_text(text.replace(_MATH, f'{_MATH}\n#include "{HEADER}"', 1))
    return copy


def largest_error() -> tuple[float, float]:
    """max |own - libm| of the sine and of the cosine on the grid (none is above 1)."""
    library = shared_library("double_sine", "grid", _GRID)
    if library is None:
        raise SystemExit("bench/double_sine.py: no C compiler")
    magnitudes = np.geomspace(1e-300, 2 * LIMIT, 100_000)
    grid = np.concatenate([np.linspace(-100.0, 100.0, 2_000_001), magnitudes, -magnitudes])
    sine, cosine = np.empty_like(grid), np.empty_like(grid)
    pointer = ctypes.POINTER(ctypes.c_double)
    ctypes.CDLL(str(library)).wmr_double_sine_grid(
        grid.ctypes.data_as(pointer), ctypes.c_int(len(grid)),
        sine.ctypes.data_as(pointer), cosine.ctypes.data_as(pointer))
    libm_sine = np.array([math.sin(x) for x in grid])
    libm_cosine = np.array([math.cos(x) for x in grid])
    return float(np.max(np.abs(sine - libm_sine))), float(np.max(np.abs(cosine - libm_cosine)))


def c_instructions(generated: Path, build: Path, config) -> int | None:
    """Instructions of the C simulator built from ``generated`` (objects under
    ``build``) on one run of ``config`` (callgrind), or None without valgrind."""
    if shutil.which("valgrind") is None:
        return None
    subprocess.run(["make", "-s", "-C", str(c_simulator.SOURCE), f"GENERATED={generated}",
                    f"BUILD_ROOT={build}"], check=True)
    run = build / "run.txt"
    run.write_text(c_simulator.input_text(config))
    done = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null",
                           str(build / "build" / "wmr_sim"), str(run), "--metrics-only"],
                          capture_output=True, text=True, check=True)
    return int(re.search(r"I\s+refs:\s+([\d,]+)", done.stderr).group(1).replace(",", ""))


def departure(first: np.ndarray, second: np.ndarray) -> str:
    """How far the run ``second`` departs from ``first`` (rows of the CSV:
    t [s], the pose x [m], y [m], theta [rad] compared)."""
    t = first[:, 0]
    difference = np.abs(first[:, _POSE] - second[:, _POSE]).max(axis=1)
    window = t <= WINDOW
    parts = [f"largest pose difference in the first {WINDOW:g} s "
             f"{np.nanmax(difference[window]):.2e}, in the whole run {np.nanmax(difference):.2e}"]
    above = np.flatnonzero(~(difference <= 1e-9))
    if len(above):
        parts.append(f"above 1e-9 from t = {t[above[0]]:g} s")
    for label, data in (("libm's", first), ("its own", second)):
        broken = np.flatnonzero(~np.all(np.isfinite(data[:, _POSE]), axis=1))
        if len(broken):
            parts.append(f"the run with {label} sine is not finite from t = {t[broken[0]]:g} s")
    # Bit patterns, so -0 differs from +0; a row not finite in either run is not counted.
    finite = np.all(np.isfinite(first), axis=1) & np.all(np.isfinite(second), axis=1)
    same = np.all(first.view(np.int64) == second.view(np.int64), axis=1) & finite
    return "; ".join(parts + [f"rows identical to the bit: {int(same.sum())} of the "
                              f"{int(finite.sum())} finite in both (of {len(t)})"])


def _use(generated: Path, config) -> None:
    """sim.simulate on the periods of ``generated``, every kind's library
    loaded, so a timing that follows loads nothing."""
    compiled.GENERATED = generated
    simulation._compiled.cache_clear()
    # Without a library sim.simulate would fall back to CasADi's interpreted
    # period (libm): every kind of the own build must have compiled.
    for kind in kinds.NAMES:
        if simulation._compiled(kind, config.scenario.trajectory, config.reference.x,
                                config.reference.y) is None:
            raise SystemExit(f"bench/double_sine.py: wmr_{kind}_period of {generated} "
                             "did not compile")


def campaign_departure(builds: list[Path], folder: Path) -> str:
    """How many runs of the recorded campaign keep every runs.csv number
    within 1e-12 with the second build's period against the first's."""
    tables = []
    for index, generated in enumerate(builds):
        _use(generated, configuration.scenario("eight", "asmc"))
        out = folder / f"campaign_{index}"
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            if main_cli(["sweep", "--config", str(CAMPAIGN), "--runs", "40", "--seed", "7",
                         "--workers", "1", "--backend", "python", "--out", str(out),
                         "--quiet"]) != 0:
                raise SystemExit("bench/double_sine.py: the campaign failed")
        with (out / "runs.csv").open() as handle:
            tables.append(list(csv.reader(handle)))
    first, second = tables
    kept, largest = 0, 0.0
    for mine, theirs in zip(first[1:], second[1:]):
        worst = 0.0
        for one, other in zip(mine, theirs):
            try:
                a, b = float(one), float(other)
            except ValueError:
                continue
            if math.isnan(a) or math.isnan(b):
                worst = worst if math.isnan(a) and math.isnan(b) else math.inf
            else:
                worst = max(worst, abs(a - b) / max(abs(a), 1.0))
        kept += worst <= 1e-12
        largest = max(largest, worst)
    return (f"{kept} of {len(first) - 1} runs keep every number within 1e-12; "
            f"the largest relative difference is {largest:.1e}")


def _run(generated: Path, config):
    _use(generated, config)
    return simulation.simulate(config)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rates", default=RATES,
                        help=f"comma-separated sampled controller rates [Hz] of the departures "
                             f"(default {RATES}); the first is also the C simulator's")
    args = parser.parse_args(argv)
    try:
        rates = [float(text) for text in args.rates.split(",")]
    except ValueError:
        parser.error(f"--rates {args.rates!r}: comma-separated numbers [Hz]")
    with tempfile.TemporaryDirectory() as cache:
        os.environ["WMR_ASMC_CACHE"] = cache
        return _measure(rates)


def _measure(rates: list[float]) -> int:
    sine_error, cosine_error = largest_error()
    print(f"own sine and cosine against libm: largest difference "
          f"{sine_error:.2e} (sine), {cosine_error:.2e} (cosine); the grid reaches "
          f"{2 * LIMIT:g} rad")
    shipped = compiled.GENERATED
    config = configuration.scenario("eight", "asmc")
    with tempfile.TemporaryDirectory() as folder:
        own = own_sine_copy(Path(folder))
        for generated in (shipped, own):      # warm: each build compiled and loaded once
            _run(generated, config)
        times = {"libm": [], "own": [], "loop": []}
        for _ in range(5):
            for label, generated in (("libm", shipped), ("own", own)):
                _use(generated, config)
                begin = time.perf_counter()
                simulation.simulate(config)
                times[label].append(time.perf_counter() - begin)
            begin = time.perf_counter()
            python_loop.rollout(config)
            times["loop"].append(time.perf_counter() - begin)
        libm, mine, loop = (statistics.median(times[k]) for k in ("libm", "own", "loop"))
        print(f"sim.simulate, libm's sine {libm:.4f} s, own sine {mine:.4f} s: "
              f"{libm / mine:.2f}x; plain-Python float loop {loop:.3f} s: "
              f"simulate is {loop / libm:.1f}x faster with libm's, {loop / mine:.1f}x with its own")
        window = config.with_values(scenario={"duration": 10.0}, sim={"control_rate": rates[0]})
        counts = [c_instructions(generated, Path(folder) / label, window)
                  for label, generated in (("libm", shipped), ("own", own))]
        if counts[0] is not None:
            print(f"C simulator, eight sampled at {rates[0]:g} Hz, 10 s: {counts[0]:,} "
                  f"instructions with libm's sine, {counts[1]:,} with its own: "
                  f"{counts[0] / counts[1]:.2f}x fewer")
        for rate in (0.0, *rates):
            case = config.with_values(sim={"control_rate": rate})
            first, second = _run(shipped, case), _run(own, case)
            print(f"control_rate {rate:g} Hz: {departure(first.data, second.data)}")
        print(f"campaign ({CAMPAIGN.name}, 40 worlds x {len(kinds.NAMES)} kinds): "
              f"{campaign_departure([shipped, own], Path(folder))}")
    compiled.GENERATED = shipped
    simulation._compiled.cache_clear()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
