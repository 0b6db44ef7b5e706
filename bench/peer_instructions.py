"""The peers of bench/peers.py counted in instructions (callgrind), not timed.

    .venv/bin/python bench/peer_instructions.py [--duration S] [--runs R] [--campaign-duration S]

Wall-time ratios on a shared 2-core host move with its load by a tenth or
more between runs minutes apart; an instruction count does not move with the
load (:data:`COUNTED_ENVIRONMENT` takes out what would still move it).  This
bench counts the work of bench/peers.py's goals under
``valgrind --tool=callgrind``, so a change to the project can be judged
against a peer without the drift:

* one run: ``sim.simulate`` and the plain-Python float loop
  (bench/python_loop.py), each the instructions of one call after a warm-up
  in the same process (a count of the warm-up alone is subtracted; both
  processes run once uncounted first, so neither count holds a compile);
* a campaign: numpy vectorised across the runs (bench/numpy_runs.py), one
  call counted the same way, and ``wmr-asmc sweep --workers 1`` as the user
  runs it, a fresh process whose C simulator children are counted too
  (``--trace-children=yes``), start-up and imports included as in the wall
  time of bench/peers.py.

What the counts do not show:

* time: instructions differ in cost (a division or a libm call takes more
  cycles than most of what the interpreter executes; numpy's loops do
  several elements per instruction), so an instruction ratio is not the
  wall-time ratio, and the goals are stated in wall time;
* quite the machine code of a timed run: valgrind offers no AVX-512, so
  numpy and glibc pick their AVX2 (or baseline) loops under it where a host
  with AVX-512 runs wider ones natively.  That raises the numpy peer's
  count, and with it the sweep's counted ratio.

bench/peers.py imports it (``--instructions``), bench/render_benchmarks.py
renders its :func:`sentence`, and it runs as this script for the counts alone.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

__all__ = ["WORKS", "COUNTED_ENVIRONMENT", "available", "counted_call", "sweep_command",
           "counted_sweep", "measure", "sentence"]

#: The counted processes' environment: callgrind counts every thread, and
#: OpenBLAS's idle workers spin for as long as the host lets them, so OpenBLAS
#: runs on the calling thread alone (what it computes is counted there); the
#: interpreter's string hashing is the same in every process.
COUNTED_ENVIRONMENT = {"OPENBLAS_NUM_THREADS": "1", "PYTHONHASHSEED": "0"}
#: The works :func:`counted_call` counts (see :func:`_work`).
WORKS = ("simulate", "python_loop", "numpy_runs")


def available() -> bool:
    """Whether valgrind is installed (Debian: ``apt-get install valgrind``)."""
    return shutil.which("valgrind") is not None


def _work(name: str, duration: float, runs: int):
    """The callable of ``name`` and a small call of the same code to warm it."""
    import numpy_runs
    import python_loop

    from wmr_asmc.model import config as configuration
    from wmr_asmc.sim.simulate import simulate

    base = configuration.scenario("eight", "asmc")
    if name == "numpy_runs":
        configs = numpy_runs.campaign_configs(base.with_values(scenario={"duration": duration}),
                                              runs)
        return (lambda: numpy_runs.rollout(configs)), (lambda: numpy_runs.rollout(configs[:2], 0.01))
    config = base.with_values(scenario={"duration": duration})
    short = base.with_values(scenario={"duration": 0.01})
    function = simulate if name == "simulate" else python_loop.rollout
    return (lambda: function(config)), (lambda: function(short))


def _total(folder: Path) -> int:
    """The instructions in every callgrind file of ``folder`` (one per process)."""
    paths = sorted(folder.glob("callgrind.*"))
    if not paths:
        raise RuntimeError(f"callgrind wrote no file in {folder}")
    total = 0
    for path in paths:
        match = re.search(r"^summary:\s+(\d+)", path.read_text(errors="replace"), re.MULTILINE)
        if match is None:
            raise RuntimeError(f"{path}: no callgrind summary line")
        total += int(match.group(1))
    return total


def _run(command: list[str]) -> None:
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True,
                          env={**os.environ, **COUNTED_ENVIRONMENT})
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(command[:4])} ... failed ({done.returncode}):\n"
                           f"{done.stderr[-3000:]}")


def _callgrind(command: list[str], children: bool = False) -> int:
    """Instructions of ``command`` (and, with ``children``, of every process it starts)."""
    if not available():
        raise RuntimeError("valgrind is not installed (Debian: apt-get install valgrind)")
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        _run(["valgrind", "--tool=callgrind", f"--trace-children={'yes' if children else 'no'}",
              f"--callgrind-out-file={folder}/callgrind.%p", *command])
        return _total(folder)


def counted_call(name: str, duration: float, runs: int = 1) -> int:
    """Instructions of one call of work ``name`` after its warm-up (callgrind)."""
    command = [sys.executable, str(Path(__file__).resolve()), "--call", name,
               "--duration", repr(duration), "--runs", str(runs)]
    # Uncounted first: a stale bytecode or compile cache is rebuilt here, not
    # in the first counted process only, which would bias the difference.
    _run(command)
    return _callgrind(command) - _callgrind([*command, "--warm-only"])


@contextlib.contextmanager
def sweep_command(duration: float, runs: int):
    """``(command, out)``: the ``wmr-asmc sweep --workers 1`` of the peers'
    campaign (bench/sweep_eight_paper.toml, ``runs`` runs of ``duration`` s)
    and the folder it writes, in a temporary folder; one untimed 1-run sweep
    first, so the C simulator's build is in neither a timing nor a count."""
    text = (HERE / "sweep_eight_paper.toml").read_text()
    text = text.replace("duration = 60.0", f"duration = {duration!r}")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "campaign.toml"
        path.write_text(text)

        def command(count: int, out: Path) -> list[str]:
            return [sys.executable, "-m", "wmr_asmc", "sweep", "--config", str(path), "--runs",
                    str(count), "--workers", "1", "--out", str(out), "--quiet"]
        _run(command(1, Path(folder) / "warm"))
        out = Path(folder) / "out"
        yield command(runs, out), out


def counted_sweep(duration: float, runs: int) -> int:
    """Instructions of one ``wmr-asmc sweep --workers 1`` process and its C
    simulator children, on bench/peers.py's campaign (:func:`sweep_command`)."""
    with sweep_command(duration, runs) as (command, _):
        return _callgrind(command, children=True)


def measure(duration: float, runs: int, campaign_duration: float) -> dict:
    """The counts and their ratios, in the terms of bench/peers.py's ratios."""
    from wmr_asmc.model import config as configuration
    from wmr_asmc.model import kinds

    dt = configuration.scenario("eight", "asmc").sim.dt
    counts = {"simulate": counted_call("simulate", duration),
              "python_loop": counted_call("python_loop", duration),
              "numpy_runs": counted_call("numpy_runs", campaign_duration, runs),
              "sweep_workers_1": counted_sweep(campaign_duration, runs)}
    periods = runs * int(round(campaign_duration / dt))
    sweep_periods = len(kinds.NAMES) * periods
    return {"single_run_duration": duration, "runs": runs, "campaign_duration": campaign_duration,
            "instructions": counts,
            "ratios": {"simulate_vs_python_loop": counts["python_loop"] / counts["simulate"],
                       "sweep_per_core_vs_numpy_runs":
                           (sweep_periods / counts["sweep_workers_1"])
                           / (periods / counts["numpy_runs"])}}


def sentence(counted: dict) -> str:
    """What :func:`measure` gave, in one paragraph (printed and rendered)."""
    count, ratio = counted["instructions"], counted["ratios"]
    return (f"Counted in instructions instead (callgrind, `bench/peer_instructions.py`, the "
            f"same work): `sim.simulate` {count['simulate'] / 1e6:.0f} M and the float loop "
            f"{count['python_loop'] / 1e6:,.0f} M on the {counted['single_run_duration']:g} s "
            f"run, {ratio['simulate_vs_python_loop']:.1f}x; numpy across the runs "
            f"{count['numpy_runs'] / 1e9:.1f} G and the sweep {count['sweep_workers_1'] / 1e9:.1f} G "
            f"(whole process, its C simulator included) on {counted['runs']} runs of "
            f"{counted['campaign_duration']:g} s, {ratio['sweep_per_core_vs_numpy_runs']:.1f}x "
            "per run-period. An instruction is not a unit of time (a division or a libm call "
            "costs more cycles than most of what the interpreter executes; numpy's loops do "
            "several elements per instruction), so these ratios are not the wall-time ratios "
            "above and decide no goal; they measure a change without the host's drift. Under "
            "valgrind numpy runs its AVX2 loops, not the AVX-512 ones a host with AVX-512 "
            "runs natively, which raises the numpy peer's count.")


def _call(name: str, duration: float, runs: int, warm_only: bool) -> None:
    function, warm = _work(name, duration, runs)
    warm()
    if not warm_only:
        function()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=60.0,
                        help="seconds of the single run (default 60, as bench/peers.py)")
    parser.add_argument("--runs", type=int, default=1000, help="campaign runs (default 1000)")
    parser.add_argument("--campaign-duration", type=float, default=2.0,
                        help="seconds of each campaign run (default 2)")
    parser.add_argument("--call", choices=WORKS, help=argparse.SUPPRESS)
    parser.add_argument("--warm-only", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.call:    # the process callgrind counts
        _call(args.call, args.duration, args.runs, args.warm_only)
        return 0
    if not available():
        parser.error("valgrind is not installed (Debian: apt-get install valgrind)")
    print(json.dumps(measure(args.duration, args.runs, args.campaign_duration), indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
