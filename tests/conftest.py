"""Shared fixtures: one simulation per configuration per session, the
hand-written numpy transcription of docs/model.md (bench/numpy_baseline.py),
and the EVA proof of the whole typed C API and the libFuzzer builds, started
as soon as collection ends so they run beside the serial tests."""

from __future__ import annotations

import atexit
import functools
import importlib.util
import shutil
import sys
import tempfile
from pathlib import Path

import pytest

from helpers.fuzz_build import PLANTED_FLAG, Build

REPOSITORY = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="session", autouse=True)
def _compile_cache(tmp_path_factory):
    """The compiled rollouts of this session in a fresh directory: no test
    reads a library an earlier session (or another checkout) left behind."""
    import os

    folder = tmp_path_factory.mktemp("wmr-asmc-cache")
    previous = os.environ.get("WMR_ASMC_CACHE")
    os.environ["WMR_ASMC_CACHE"] = str(folder)
    yield folder
    if previous is None:
        os.environ.pop("WMR_ASMC_CACHE", None)
    else:
        os.environ["WMR_ASMC_CACHE"] = previous


@functools.lru_cache(maxsize=None)
def _simulate(config):
    from wmr_asmc.sim.simulate import simulate

    return simulate(config)


@pytest.fixture(scope="session")
def simulated():
    """``simulated(config) -> sim.simulate.Run``, cached: several tests read the
    same run (a Config is a frozen, hashable dataclass)."""
    return _simulate


@pytest.fixture(scope="session")
def numpy_baseline():
    """The independent numpy transcription of the spec's closed loop."""
    path = REPOSITORY / "bench" / "numpy_baseline.py"
    spec = importlib.util.spec_from_file_location("numpy_baseline", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module          # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


# -- work started ahead, beside the serial tests -------------------------
#
# The EVA proof of the whole typed C API (Frama-C, a minute or more) and the
# libFuzzer builds (clang on every generated C file, with ASan and UBSan)
# would each add their time to the suite's at their tests' turn.  Started as
# soon as the selection is known, they run beside the tests, which run one
# after the other, and are done before the tests that need them are reached.


def _start_proof(folder: Path, session):
    from wmr_asmc.verify import run

    verify = Path(__file__).resolve().parent / "verify"
    alone = all(Path(item.path).resolve().is_relative_to(verify) for item in session.items)
    # One analysis at a time beside other tests, niced as the fuzz builds are,
    # so a test that uses both cores (a Dask cluster, parallel compilers) gets
    # most of them; two, at normal priority, when the selection is tests/verify alone.
    return run.start_all(folder, jobs=2 if alone else 1, niceness=0 if alone else 10)


#: fixture -> start(folder, session): a handle with wait() and cancel().
_AHEAD = {"eva_checks": _start_proof,
          "fuzz_binaries": lambda folder, session: Build(folder),
          "fuzz_planted": lambda folder, session: Build(folder, PLANTED_FLAG,
                                                        precisions=("double",))}
#: fixture -> {"folder", and "handle" or "error" of its start, "failed"}.
_STARTED = pytest.StashKey[dict]()


def pytest_collection_finish(session):
    """Start the work ahead of each fixture a selected test asks for."""
    config = session.config
    if config.option.collectonly or session.testsfailed:
        return
    started = config.stash.setdefault(_STARTED, {})
    for fixture, start in _AHEAD.items():
        if not any(fixture in getattr(item, "fixturenames", ()) for item in session.items):
            continue
        entry = started[fixture] = {"folder": Path(tempfile.mkdtemp(prefix=f"wmr-asmc-{fixture}-"))}
        # The folder goes at exit, after the interpreter has joined the work
        # still running; a failed one keeps it.
        atexit.register(_remove_unless_failed, entry)
        try:
            entry["handle"] = start(entry["folder"], session)
        except Exception as error:   # raised by the fixture, in the test that needs it
            entry["error"] = error
            continue
        # An interrupted run ends what has not finished.
        config.add_cleanup(entry["handle"].cancel)


def _remove_unless_failed(entry: dict) -> None:
    if not entry.get("failed"):
        shutil.rmtree(entry["folder"], ignore_errors=True)


def _ahead(request, fixture: str, tmp_path_factory):
    """What ``fixture``'s work gave, started ahead if it was (else now)."""
    entry = request.config.stash.get(_STARTED, {}).get(fixture)
    if entry is None:                # not started: no selected test needed it then
        entry = {"folder": tmp_path_factory.mktemp(fixture)}
        entry["handle"] = _AHEAD[fixture](entry["folder"], request.session)
    if "error" in entry:
        entry["failed"] = True
        raise entry["error"]
    try:
        return entry["handle"].wait()
    except BaseException:
        entry["failed"] = True
        entry["handle"].cancel()
        raise


@pytest.fixture(scope="session")
def eva_checks(request, tmp_path_factory):
    """Every ``verify.run.Check`` of the typed C API (every kind, precision and
    function); a failed proof keeps its drivers and logs."""
    checks = _ahead(request, "eva_checks", tmp_path_factory)
    if any(check.problems for check in checks):
        entry = request.config.stash.get(_STARTED, {}).get("eva_checks")
        if entry is not None:
            entry["failed"] = True
            print(f"EVA drivers and logs kept in {entry['folder']}")
    return checks


@pytest.fixture(scope="session")
def fuzz_binaries(request, tmp_path_factory):
    """precision -> the libFuzzer harness of the typed controller API."""
    return _ahead(request, "fuzz_binaries", tmp_path_factory)


@pytest.fixture(scope="session")
def fuzz_planted(request, tmp_path_factory):
    """{"double": the harness built with a planted false property}."""
    return _ahead(request, "fuzz_planted", tmp_path_factory)
