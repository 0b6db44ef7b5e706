"""Shared fixtures: one simulation per configuration per session, the
hand-written numpy transcription of docs/model.md (bench/numpy_baseline.py),
and the EVA proof of the whole typed C API, started as soon as collection ends."""

from __future__ import annotations

import functools
import importlib.util
import shutil
import sys
import tempfile
from pathlib import Path

import pytest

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

#: The test that needs every EVA check (tests/verify/test_eva.py).
_EVA_TEST = "test_verify_eva_every_function_of_every_kind_and_precision_is_proved"
#: ``verify.run.start_all``'s analyses, once started.
_EVA = {}


def pytest_collection_modifyitems(session, config, items):
    """Start the EVA proof when the run includes the test that needs it.

    The proof is minutes of Frama-C, one analysis at a time, while the rest
    of the suite runs one test at a time: started here it has the second core
    to itself, and it is done before its test is reached instead of adding its
    minutes to the suite's wall time."""
    if any(item.name == _EVA_TEST for item in items):
        from wmr_asmc.verify import run

        folder = Path(tempfile.mkdtemp(prefix="wmr-asmc-eva-"))
        config.add_cleanup(lambda: shutil.rmtree(folder, ignore_errors=True))
        # One analysis at a time beside other tests (they keep the other core
        # busy); two when the run holds only tests/verify.
        alone = all("verify" in item.path.parts for item in items)
        started = run.start_all(folder, jobs=2 if alone else 1)
        # Cleanups run last first: an interrupted run drops the analyses not
        # begun, then removes their folder.
        config.add_cleanup(started.cancel)
        _EVA["started"] = started


@pytest.fixture(scope="session")
def eva_checks(tmp_path_factory):
    """Every ``verify.run.Check`` of the typed C API (every kind, precision and
    function), from the analyses started at the end of collection if they were."""
    if "started" in _EVA:
        return _EVA["started"].wait()
    from wmr_asmc.verify import run

    return run.check_all(tmp_path_factory.mktemp("eva"), jobs=2)
