"""Building and running the Cortex-M firmware under QEMU, for the MCU tests."""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

__all__ = ["BUILD", "MCU", "kv", "make", "run_fw"]

MCU = Path(__file__).resolve().parents[2] / "mcu"
#: The Cortex-M4F float build (mcu/Makefile's default target).
BUILD = MCU / "build"


def make(*goals: str, target: str = "m4f", precision: str | None = None) -> None:
    """``make -C mcu`` the goals for a board; fails the test on a build error."""
    variables = [f"TARGET={target}"] + ([f"PRECISION={precision}"] if precision else [])
    proc = subprocess.run(["make", "-C", str(MCU), "-s", *variables, *goals],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def run_fw(name, *args, timeout_s=20, build=BUILD):
    """Run build/NAME.elf in QEMU via mcu/run.sh; returns (status, stdout)."""
    proc = subprocess.run(
        ["./run.sh", str(Path(build) / f"{name}.elf"), *args],
        cwd=MCU, capture_output=True, text=True,
        env={"PATH": "/usr/bin:/bin", "QEMU_TIMEOUT": str(timeout_s)},
        timeout=timeout_s + 15,
    )
    return proc.returncode, proc.stdout


def kv(out, key):
    """The value of a ``key=value`` line the firmware printed."""
    m = re.search(rf"^{key}=(\S+)$", out, re.M)
    assert m, f"{key}= not in output:\n{out}"
    return m.group(1)
