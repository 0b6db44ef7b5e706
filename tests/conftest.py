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


# -- the EVA proof of the whole typed C API, in the background -------------

#: The proof's folder and analyses (or the error that stopped their start).
_PROOF = pytest.StashKey[dict]()
#: The fixture of the tests that need the proof.
_FIXTURE = "eva_checks"


def pytest_collection_finish(session):
    """Start the EVA proof and the libFuzzer builds when a selected test needs them."""
    config = session.config
    if config.option.collectonly or session.testsfailed:
        return
    _start_proof(session)
    _start_fuzz_builds(session)


def _selected(session, fixture: str) -> bool:
    return any(fixture in getattr(item, "fixturenames", ()) for item in session.items)


def _start_proof(session):
    """Start the EVA proof when a selected test needs it.

    The proof is Frama-C for a minute or more, while the suite runs its tests
    one after the other: started as soon as the selection is known, it runs
    beside them, and it is done before its test is reached instead of adding
    its time to the suite's."""
    config = session.config
    if not _selected(session, _FIXTURE):
        return
    verify = Path(__file__).resolve().parent / "verify"
    alone = all(Path(item.path).resolve().is_relative_to(verify) for item in session.items)
    proof = {"folder": Path(tempfile.mkdtemp(prefix="wmr-asmc-eva-"))}
    config.stash[_PROOF] = proof
    # The drivers and logs go at exit, after the interpreter has joined the
    # analyses still running; a failed proof keeps them.
    atexit.register(_remove_unless_failed, proof)
    try:
        from wmr_asmc.verify import run

        # One analysis at a time beside other tests (they keep the other core
        # busy); two when the selection is tests/verify alone.
        proof["analyses"] = run.start_all(proof["folder"], jobs=2 if alone else 1)
    except Exception as error:       # raised by the fixture, in the test that needs it
        proof["error"] = error
        return
    # An interrupted run drops the analyses not begun.
    config.add_cleanup(proof["analyses"].cancel)


def _remove_unless_failed(proof: dict) -> None:
    if not proof.get("failed"):
        shutil.rmtree(proof["folder"], ignore_errors=True)


@pytest.fixture(scope="session")
def eva_checks(request, tmp_path_factory):
    """Every ``verify.run.Check`` of the typed C API (every kind, precision and
    function), from the analyses started when collection finished."""
    proof = request.config.stash.get(_PROOF, None)
    if proof is None:                # not started: this test was not selected then
        from wmr_asmc.verify import run

        return run.check_all(tmp_path_factory.mktemp("eva"), jobs=2)
    if "error" in proof:
        proof["failed"] = True
        raise proof["error"]
    try:
        checks = proof["analyses"].wait()
    except BaseException:
        proof["failed"] = True
        proof["analyses"].cancel()
        raise
    if any(check.problems for check in checks):
        proof["failed"] = True
        print(f"EVA drivers and logs kept in {proof['folder']}")
    return checks


# -- the libFuzzer builds, in the background -----------------------------

#: fixture -> the build started for it (helpers.fuzz_build.Build).
_FUZZ = pytest.StashKey[dict]()
#: The fixtures of the fuzz tests (tests/test_fuzz_controller.py) and the
#: build each needs: (flags of fuzz/build.sh, precisions).
_FUZZ_BUILDS = {"fuzz_binaries": ((), ("double", "float")),
                "fuzz_planted": ((PLANTED_FLAG,), ("double",))}


def _start_fuzz_builds(session):
    """Start each fuzz/build.sh a selected test needs."""
    wanted = [fixture for fixture in _FUZZ_BUILDS if _selected(session, fixture)]
    if not wanted:
        return
    folder = Path(tempfile.mkdtemp(prefix="wmr-asmc-fuzz-"))
    # At exit, after every build has ended (a cleanup below ends those still running).
    atexit.register(shutil.rmtree, folder, True)
    builds = session.config.stash.setdefault(_FUZZ, {})
    for fixture in wanted:
        flags, precisions = _FUZZ_BUILDS[fixture]
        builds[fixture] = Build(folder / fixture, *flags, precisions=precisions)
        session.config.add_cleanup(builds[fixture].cancel)


def _fuzz_build(request, fixture: str, tmp_path_factory) -> dict[str, Path]:
    build = request.config.stash.get(_FUZZ, {}).get(fixture)
    if build is None:                # not started: no selected test needed it then
        flags, precisions = _FUZZ_BUILDS[fixture]
        build = Build(tmp_path_factory.mktemp(fixture), *flags, precisions=precisions)
    return build.wait()


@pytest.fixture(scope="session")
def fuzz_binaries(request, tmp_path_factory):
    """precision -> the libFuzzer harness of the typed controller API."""
    return _fuzz_build(request, "fuzz_binaries", tmp_path_factory)


@pytest.fixture(scope="session")
def fuzz_planted(request, tmp_path_factory):
    """{"double": the harness built with a planted false property}."""
    return _fuzz_build(request, "fuzz_planted", tmp_path_factory)
