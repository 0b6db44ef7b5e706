"""EVA over every public function of the typed C API, kind by kind, precision by precision.

One :class:`Check` per (controller kind, precision, API function): the driver
of :mod:`verify.driver` is written into a folder, EVA runs from the function's
entry point over the driver, ``wmr_<kind>_controller.c`` (which holds the
step's statements inline) and ``wmr_controller.c`` of ``generated/<precision>/``,
and the check passes only with 0 alarms, every ACSL property proved, the
analysis complete, and every path marker (success and fault) reached.
"""

from __future__ import annotations

import time
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from wmr_asmc.codegen.precision import PRECISIONS
from wmr_asmc.codegen.tree import GENERATED
from wmr_asmc.model.controller import CONTROLLERS

from . import eva
from .driver import ENTRY_POINTS, driver_source

__all__ = ["MARKERS", "Check", "Analyses", "sources", "check", "start_all", "check_all"]

#: API function -> the path markers its entry point must reach.
MARKERS = {"init": {"ok", "fault"}, "reset": {"ok", "fault"}, "step": {"ok", "fault"},
           "step (exact)": {"ok", "fault"}, "check_inputs": {"ok", "fault"},
           "zero_output": {"ok"}, "presets": {"ok"}}


@dataclass
class Check:
    """The verdict of EVA on one function of one kind in one precision."""

    kind: str
    precision: str
    function: str
    verdict: eva.Verdict
    seconds: float

    @property
    def problems(self) -> list[str]:
        """Why the check fails (empty: proved)."""
        found = list(self.verdict.alarms)
        if self.verdict.alarm_count != 0:
            found.append(f"EVA counts {self.verdict.alarm_count} alarm(s)")
        if self.verdict.proved != self.verdict.total:
            found.append(f"{self.verdict.total - self.verdict.proved} of "
                         f"{self.verdict.total} properties not proved")
        missing = MARKERS[self.function] - self.verdict.reached
        if missing:
            found.append("path never reached (dead, so proves nothing): "
                         + ", ".join(sorted(missing)))
        if not self.verdict.complete:
            found.append("analysis did not complete")
        return found

    def record(self) -> dict:
        """JSON-ready summary (docs/results/raw/verification.json)."""
        return {"kind": self.kind, "precision": self.precision, "function": self.function,
                "alarms": len(self.verdict.alarms), "properties_proved": self.verdict.proved,
                "properties_total": self.verdict.total,
                "statements_reached": self.verdict.statements[0],
                "statements_total": self.verdict.statements[1],
                "proved": not self.problems, "seconds": round(self.seconds, 1)}


def sources(kind: str, precision: str, driver: Path, generated: Path = GENERATED
            ) -> tuple[list[Path], list[Path]]:
    """(C sources, include folders) of one kind and precision; writes the driver first."""
    built = Path(generated) / precision
    driver.write_text(driver_source(kind, PRECISIONS[precision]))
    files = [driver, built / f"wmr_{kind}_controller.c", built / "wmr_controller.c"]
    return files, [built, Path(generated)]


def check(kind: str, precision: str, function: str, folder: Path,
          generated: Path = GENERATED) -> Check:
    """EVA on ``function`` of ``wmr_<kind>_controller`` in ``precision``."""
    files, include = sources(kind, precision, _driver(kind, precision, function, folder),
                             generated)
    return _analysed(kind, precision, function, files, include, folder)


def _driver(kind: str, precision: str, function: str, folder: Path) -> Path:
    return Path(folder) / f"{kind}_{precision}_{ENTRY_POINTS[function]}.c"


def _analysed(kind: str, precision: str, function: str, files: list[Path],
              include: list[Path], folder: Path, niceness: int = 0) -> Check:
    """EVA from ``function``'s entry point over ``files`` (its driver written);
    the log beside the driver."""
    start = time.monotonic()
    verdict, log = eva.analyse(files, include, ENTRY_POINTS[function], niceness)
    _driver(kind, precision, function, folder).with_suffix(".log").write_text(log)
    return Check(kind, precision, function, verdict, time.monotonic() - start)


@dataclass
class Analyses:
    """The analyses of :func:`start_all`, under way."""

    pool: ThreadPoolExecutor
    futures: list[Future]

    def wait(self) -> list[Check]:
        """The checks, in the order they were started, once all are done."""
        return [future.result() for future in self.futures]

    def cancel(self) -> None:
        """Drop the analyses not begun yet (the running ones end on their own)."""
        self.pool.shutdown(wait=False, cancel_futures=True)


def start_all(folder: Path, kinds=CONTROLLERS, precisions=tuple(PRECISIONS),
              functions=tuple(ENTRY_POINTS), generated: Path = GENERATED,
              jobs: int = 2, niceness: int = 0) -> Analyses:
    """Every (kind, precision, function) started, ``jobs`` EVA runs at a time in
    threads of their own, in the order of ``kinds``, ``precisions``, ``functions``
    (each under ``nice -n niceness`` when that is > 0).

    Every driver is written before this returns, in the caller's thread: the
    drivers are built from CasADi Functions, so CasADi is used from one thread
    only, and the threads run nothing but Frama-C.  The caller can go on with
    other work while they run; one that gives up on them calls
    :meth:`Analyses.cancel`, or its interpreter's exit waits for every one.
    """
    cases = [(kind, precision, function) for kind in kinds for precision in precisions
             for function in functions]
    Path(folder).mkdir(parents=True, exist_ok=True)
    prepared = [(case, sources(case[0], case[1], _driver(*case, folder), generated))
                for case in cases]
    pool = ThreadPoolExecutor(max_workers=max(1, jobs))
    futures = [pool.submit(_analysed, *case, files, include, folder, niceness)
               for case, (files, include) in prepared]
    return Analyses(pool, futures)


def check_all(folder: Path, kinds=CONTROLLERS, precisions=tuple(PRECISIONS),
              functions=tuple(ENTRY_POINTS), generated: Path = GENERATED,
              jobs: int = 2) -> list[Check]:
    """Every (kind, precision, function) checked, ``jobs`` EVA runs at a time."""
    analyses = start_all(folder, kinds, precisions, functions, generated, jobs)
    try:
        return analyses.wait()
    finally:
        analyses.cancel()
