"""Shared fixtures: one simulation per configuration per session, and the
hand-written numpy transcription of the spec (bench/numpy_baseline.py)."""

from __future__ import annotations

import functools
import importlib.util
import sys
from pathlib import Path

import pytest

REPOSITORY = Path(__file__).resolve().parent.parent


@functools.lru_cache(maxsize=None)
def _simulate(config):
    from sim.simulate import simulate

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
