"""fuzz/build.sh as a process of its own, started ahead of the tests that need it.

The suite starts the libFuzzer builds when collection finishes (tests/conftest.py),
niced, so they take the second core's idle time beside the serial tests
instead of adding their seconds to the suite's: clang compiles every
generated C file of a precision with ASan and UBSan.
"""

from __future__ import annotations

import os
import signal
import subprocess
from pathlib import Path

__all__ = ["REPOSITORY", "PLANTED_FLAG", "Build"]

REPOSITORY = Path(__file__).resolve().parent.parent.parent
#: The define that plants a false property in the harness (fuzz/fuzz_controller.c).
PLANTED_FLAG = "-DWMR_FUZZ_PLANTED_FALSE_PROPERTY"


class Build:
    """One run of fuzz/build.sh into ``out`` (its own process group)."""

    def __init__(self, out: Path, *flags: str, precisions: tuple[str, ...] = ("double", "float")):
        self.out, self.precisions = Path(out), precisions
        # Niced: beside the serial tests the build must not take their core.
        self.process = subprocess.Popen(
            ["nice", "-n", "10", "bash", str(REPOSITORY / "fuzz" / "build.sh"), str(out), *flags],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
            env={**os.environ, "WMR_FUZZ_PRECISIONS": " ".join(precisions)})

    def wait(self) -> dict[str, Path]:
        """precision -> the fuzzer binary, once built."""
        _, errors = self.process.communicate()
        if self.process.returncode != 0:
            raise RuntimeError(f"fuzz/build.sh {self.out} failed ({self.process.returncode}):\n"
                               f"{errors[-3000:]}")
        return {precision: self.out / f"fuzz_controller_{precision}"
                for precision in self.precisions}

    def cancel(self) -> None:
        """End the build and its compilers if it is still running."""
        if self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGKILL)
            self.process.communicate()
