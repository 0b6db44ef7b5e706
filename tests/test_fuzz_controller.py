"""libFuzzer (clang, ASan + UBSan) on the typed controller API, for a fixed
number of executions from a fixed seed, so a run is the same on a loaded
machine as on an idle one (no time-bounded assertion).

The long run is bench/fuzz_long.sh.  A planted false property proves the
fuzzer reaches the control law (not only the input guard) within the budget.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

#: Executions per precision in the test suite (about 2 s each here).
BUDGET = 200_000
#: Executions allowed to find the planted property (seed 1 finds it in < 1,000).
PLANTED_BUDGET = 1_000_000


def fuzz(binary: Path, work: Path, executions: int) -> subprocess.CompletedProcess:
    corpus = work / "corpus"
    corpus.mkdir(parents=True, exist_ok=True)
    return subprocess.run([str(binary), f"-runs={executions}", "-seed=1",
                           f"-artifact_prefix={work}/", str(corpus)],
                          capture_output=True, text=True, timeout=600)


@pytest.mark.parametrize("precision", ["double", "float"])
def test_fuzz_controller_api_contract_holds(fuzz_binaries, precision, tmp_path):
    done = fuzz(fuzz_binaries[precision], tmp_path, BUDGET)
    assert done.returncode == 0, done.stderr[-3000:]
    assert not list(tmp_path.glob("crash-*"))
    runs = int(re.search(r"Done (\d+) runs", done.stderr).group(1))
    assert runs >= BUDGET, done.stderr[-2000:]


def test_fuzz_controller_finds_a_planted_false_property(fuzz_binaries, fuzz_planted, tmp_path):
    # Both harnesses are built by tests/conftest.py, ahead, beside the other tests.
    done = fuzz(fuzz_planted["double"], tmp_path, PLANTED_BUDGET)
    assert done.returncode != 0
    crashes = list(tmp_path.glob("crash-*"))
    assert len(crashes) == 1
    # The input that breaks the planted property satisfies the real contract.
    replay = subprocess.run([str(fuzz_binaries["double"]), str(crashes[0])],
                            capture_output=True, text=True, timeout=60)
    assert replay.returncode == 0, replay.stderr[-2000:]
