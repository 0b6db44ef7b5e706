"""Instructions per ASMC controller step: generated C vs. hand-written C (callgrind).

Both are compiled with gcc -O2 (same flags) and run by bench/handwritten/driver.c
over the golden rows of wmr_asmc_step; the driver first checks both against the
golden outputs.  ``valgrind --tool=callgrind --toggle-collect=<step>`` counts the
instructions inside the step, libm calls included.  Target: generated <= 1.05x.

    .venv/bin/python bench/codegen_step_instructions.py [--repeat N]
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parents[1]

from wmr_asmc.codegen import compile as build  # noqa: E402

HANDWRITTEN = REPOSITORY / "bench" / "handwritten"
TARGET = 1.05


def driver(precision: str, folder: Path) -> Path:
    output = folder / f"driver_{precision}"
    command = ["gcc", *build.STRICT, "-O2", f"-DWMR_REAL={precision}",
               f"-DWMR_HANDWRITTEN_FLOAT={1 if precision == 'float' else 0}",
               f"-I{build.GENERATED}", f"-I{build.GENERATED / precision}", f"-I{HANDWRITTEN}",
               str(HANDWRITTEN / "driver.c"), str(HANDWRITTEN / "asmc_step.c"),
               str(build.GENERATED / precision / "wmr_asmc_step.c"), "-o", str(output), "-lm"]
    if precision == "float":
        command.insert(1, "-Wdouble-promotion")
    subprocess.run(command, check=True)
    return output


def instructions(binary: Path, which: str, repeat: int, folder: Path) -> tuple[float, str]:
    symbol = "wmr_asmc_step" if which == "generated" else "handwritten_asmc_step"
    out = folder / f"callgrind.{binary.name}.{which}"
    done = subprocess.run(["valgrind", "--tool=callgrind", f"--toggle-collect={symbol}",
                           f"--callgrind-out-file={out}", str(binary), which, str(repeat)],
                          capture_output=True, text=True, check=True)
    calls = int(re.search(r"calls (\d+)", done.stdout).group(1))
    total = int(re.search(r"^totals: (\d+)", out.read_text(), re.M).group(1))
    return total / calls, done.stdout.strip()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=50)
    args = parser.parse_args(argv)
    print(f"{'precision':9s} {'generated':>10s} {'hand-written':>13s} {'ratio':>6s}  (instructions per step)")
    worst = 0.0
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        for precision in ("double", "float"):
            binary = driver(precision, folder)
            generated, report = instructions(binary, "generated", args.repeat, folder)
            handwritten, _ = instructions(binary, "handwritten", args.repeat, folder)
            ratio = generated / handwritten
            worst = max(worst, ratio)
            print(f"{precision:9s} {generated:10.0f} {handwritten:13.0f} {ratio:6.2f}   [{report}]")
    print(f"target: generated <= {TARGET:.2f}x hand-written: "
          f"{'met' if worst <= TARGET else 'NOT met'} (worst {worst:.2f}x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
