"""Compile the generated C and its check programs (used by tests/ and bench/).

Every build uses strict flags, ``-std=c99 -Wall -Wextra -Werror -pedantic``
and ``-Wmissing-prototypes -Wstrict-prototypes`` (every external function of
the generated C is declared by its own header); each precision adds its
:attr:`Precision.strict_flags` (float: ``-Wdouble-promotion``, so an implicit
float -> double conversion is an error, not a silent slowdown).
"""

from __future__ import annotations

import concurrent.futures
import os
import subprocess
from pathlib import Path

from wmr_asmc.model import kinds

from .precision import PRECISIONS
from .tree import GENERATED, REPOSITORY

__all__ = ["STRICT", "SANITIZERS", "ARM_FLAGS", "CHECK_PROGRAMS", "KINDS_SOURCE",
           "function_sources", "every_source", "api_sources", "compile_program",
           "compile_objects", "undefined_symbols"]

STRICT = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-Wmissing-prototypes",
          "-Wstrict-prototypes"]
# float-cast-overflow: gcc's "undefined" leaves out a float-to-int conversion
# out of range, which the float build's own math must never make.
SANITIZERS = ["-O1", "-g", "-fno-omit-frame-pointer",
              "-fsanitize=address,undefined,float-cast-overflow",
              "-fno-sanitize-recover=all"]
#: Cortex-M4F with its single-precision FPU, hard-float ABI.
ARM_FLAGS = ["-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard"]
CHECK_PROGRAMS = REPOSITORY / "codegen" / "c"
#: The kinds table's source: it names every kind's typed API, so it is neither a
#: Function source nor part of one kind's API.
KINDS_SOURCE = "wmr_kinds.c"


def _precision_flags(precision: str) -> list[str]:
    return list(PRECISIONS[precision].strict_flags)


def function_sources(precision: str, root: Path = GENERATED) -> list[Path]:
    """The raw CasADi Function sources of one precision."""
    return sorted(p for p in (Path(root) / precision).glob("wmr_*.c")
                  if not p.name.endswith("_controller.c") and p.name != KINDS_SOURCE)


def api_sources(precision: str, root: Path = GENERATED) -> list[Path]:
    """The typed controller API sources of every kind (and the steps they call)."""
    folder = Path(root) / precision
    return [folder / "wmr_controller.c",
            *[folder / f"wmr_{kind}_controller.c" for kind in kinds.NAMES],
            *[folder / f"wmr_{kind}_step.c" for kind in kinds.NAMES]]


def every_source(precision: str, root: Path = GENERATED) -> list[Path]:
    """Every generated C source of one precision: Functions, typed API, kinds table."""
    return sorted((Path(root) / precision).glob("wmr_*.c"))


def compile_program(main: Path, sources: list[Path], output: Path, precision: str,
                    sanitize: bool = False, root: Path = GENERATED,
                    compiler: str = "gcc", extra: tuple[str, ...] = ()) -> Path:
    """Build ``main`` with ``sources`` into ``output`` (``extra``: more compiler
    flags, e.g. ``-ffast-math``); CalledProcessError with the log."""
    flags = STRICT + _precision_flags(precision) + (SANITIZERS if sanitize else ["-O2"]) \
        + list(extra)
    command = [compiler, *flags, f"-DWMR_REAL={precision}", f"-I{Path(root)}",
               f"-I{Path(root) / precision}", str(main), *map(str, sources), "-o", str(output), "-lm"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        raise subprocess.CalledProcessError(done.returncode, command, done.stdout, done.stderr)
    return output


def compile_objects(sources: list[Path], folder: Path, precision: str,
                    compiler: str = "gcc", extra: tuple[str, ...] = ()) -> list[Path]:
    """Compile each source to an object in ``folder`` (-O2, strict flags), in
    the order of ``sources``; the compilers run side by side, one per core."""
    def one(source: Path) -> Path:
        target = Path(folder) / (source.stem + ".o")
        command = [compiler, *STRICT, *_precision_flags(precision), "-O2", *extra,
                   "-c", str(source), "-o", str(target)]
        done = subprocess.run(command, capture_output=True, text=True)
        if done.returncode != 0:
            raise subprocess.CalledProcessError(done.returncode, command, done.stdout, done.stderr)
        return target
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        return list(pool.map(one, sources))


def undefined_symbols(objects: list[Path], nm: str = "nm") -> set[str]:
    """Every symbol the objects need from elsewhere (``nm -u``)."""
    done = subprocess.run([nm, "-u", *map(str, objects)], capture_output=True, text=True,
                          check=True)
    return {line.split()[-1] for line in done.stdout.splitlines()
            if line.strip() and not line.endswith(":")}
