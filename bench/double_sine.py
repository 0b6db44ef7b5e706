"""What the double build would gain, and lose, with a sine and cosine of its own.

    .venv/bin/python bench/double_sine.py [--rate HZ]

The double build calls libm's ``sin`` and ``cos`` (gcc pairs them into one
``sincos``), a large share of ``sim.simulate``'s time on the host.  The
float build has its own (``generated/float/wmr_float_math.h``).  This bench
builds the double period with its own too: the same scheme in double (one
Cody-Waite reduction in three parts of pi/2, fdlibm's kernel polynomials on
[-pi/4, pi/4], libm beyond 2^20 rad), in a copy of generated/double in a
temporary folder, and reports, for the 60 s eight with ASMC (paper preset):

* the largest difference of the own sine and cosine from libm's, on a grid
  of 2 10^6 angles in [-100, 100] rad;
* ``sim.simulate`` with libm's and with the own sine, and the plain-Python
  float loop (bench/python_loop.py), timed in turn (five each, medians);
* the instructions (``valgrind --tool=callgrind``) of the C simulator
  (sim/c/, which the sweep runs) on the first 10 s of the eight, sampled at
  ``--rate`` as in a campaign, built from either copy;
* how far the run with the own sine departs from the run with libm's, with
  the controller continuous and sampled at ``--rate``: the simulation paths
  compared bit for bit in the tests (the compiled period against CasADi's
  interpreted one, which calls libm; the C simulator against sim.simulate)
  agree only while every path rounds each sine alike.

The reference is CasADi's C in both builds (libm); only the generated
period and its parts change.  Nothing in the repository is modified.
"""

from __future__ import annotations

import argparse
import math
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
from wmr_asmc.sim import c_simulator, compiled  # noqa: E402
from wmr_asmc.sim import simulate as simulation  # noqa: E402
from wmr_asmc.util.native import shared_library  # noqa: E402

HEADER = "wmr_double_sine.h"
#: The window [s] the tests compare the C simulator with sim.simulate over (2 s runs).
WINDOW = 2.0
#: Largest |x| [rad] of the own reduction: |k| <= 2^20 keeps k times each 33-bit part exact.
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
    x = fabs(x) <= @LIMIT@ ? x : 0.0;
    biased = (int64_t)(x * 0.63661977236758138243 + (@LIMIT@ + 0.5));
    r = (double)biased - @LIMIT@;
    r = ((x - r * 1.57079632673412561417e+00) - r * 6.07710050630396597660e-11)
        - r * 2.02226624879595063154e-21;
    quadrant = (uint64_t)biased + (sine ? 0u : 1u);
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
_CALL = re.compile(r"\b(sin|cos)\(")
_MATH = "#include <math.h>"


def own_sine_copy(folder: Path) -> Path:
    """generated/ copied to ``folder``, its double C calling wmr_sin and wmr_cos."""
    copy = folder / "generated"
    shutil.copytree(compiled.GENERATED, copy)
    (copy / "double" / HEADER).write_text(_SOURCE)
    for path in (copy / "double").glob("*.c"):
        text = path.read_text()
        if _CALL.search(text):
            text = _CALL.sub(lambda m: f"wmr_{m.group(1)}(", text)
            path.write_text(text.replace(_MATH, f'{_MATH}\n#include "{HEADER}"', 1))
    return copy


def largest_error() -> tuple[float, float]:
    """max |own - libm| of the sine and of the cosine on the grid."""
    import ctypes

    library = shared_library("double_sine", "grid", _GRID)
    if library is None:
        raise SystemExit("bench/double_sine.py: no C compiler")
    grid = np.linspace(-100.0, 100.0, 2_000_001)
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
    """How far the run ``second`` departs from ``first`` (rows of the CSV)."""
    t = first[:, 0]
    difference = np.abs(first[:, 1:4] - second[:, 1:4]).max(axis=1)
    window = t <= WINDOW
    parts = [f"largest pose difference in the first {WINDOW:g} s {difference[window].max():.2e}"]
    above = np.flatnonzero(~(difference <= 1e-9))
    if len(above):
        parts.append(f"above 1e-9 from t = {t[above[0]]:g} s")
    for label, data in (("libm's", first), ("its own", second)):
        broken = np.flatnonzero(~np.all(np.isfinite(data[:, 1:4]), axis=1))
        if len(broken):
            parts.append(f"the run with {label} sine is not finite from t = {t[broken[0]]:g} s")
    same = int(np.sum(np.all(first == second, axis=1)))
    return "; ".join(parts + [f"rows identical to the bit: {same} of {len(t)}"])


def _use(generated: Path) -> None:
    compiled.GENERATED = generated
    simulation._compiled.cache_clear()


def _run(generated: Path, config):
    _use(generated)
    return simulation.simulate(config)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rate", type=float, default=100.0,
                        help="sampled controller rate [Hz] of the departure (default 100)")
    args = parser.parse_args(argv)
    sine_error, cosine_error = largest_error()
    print(f"own sine and cosine against libm on [-100, 100] rad: largest difference "
          f"{sine_error:.2e} (sine), {cosine_error:.2e} (cosine)")
    shipped = compiled.GENERATED
    config = configuration.scenario("eight", "asmc")
    with tempfile.TemporaryDirectory() as folder:
        own = own_sine_copy(Path(folder))
        for generated in (shipped, own):      # warm: each build compiled and loaded once
            _run(generated, config)
        times = {"libm": [], "own": [], "loop": []}
        for _ in range(5):
            for label, generated in (("libm", shipped), ("own", own)):
                _use(generated)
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
        window = config.with_values(scenario={"duration": 10.0}, sim={"control_rate": args.rate})
        counts = [c_instructions(generated, Path(folder) / label, window)
                  for label, generated in (("libm", shipped), ("own", own))]
        if counts[0] is not None:
            print(f"C simulator, eight sampled at {args.rate:g} Hz, 10 s: {counts[0]:,} "
                  f"instructions with libm's sine, {counts[1]:,} with its own: "
                  f"{counts[0] / counts[1]:.2f}x fewer")
        for rate in (0.0, args.rate):
            case = config.with_values(sim={"control_rate": rate})
            first, second = _run(shipped, case), _run(own, case)
            print(f"control_rate {rate:g} Hz: {departure(first.data, second.data)}")
    _use(shipped)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
