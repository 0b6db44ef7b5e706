"""The whole ``generated/`` tree: build it in memory, write it, compare it.

Layout (documented in generated/README.md, which is generated too)::

    generated/
      README.md               what is here and how to rebuild it
      wmr_dimensions.h        sizes and index enums (precision independent)
      wmr_version.h           package version and model hash (precision independent)
      wmr_test_vectors.h      golden vectors from CasADi (precision independent)
      double/  float/         one directory per precision, same file and symbol
                              names in both (a program links one precision):
        wmr_<function>.c/.h   CasADi C of each Function of model.catalog.build_all()
        wmr_<kind>_period.c/.h  the period: a loop over its parts' C (codegen/period.py)
        wmr_controller.c/.h   typed API: status codes, output struct, input guard,
                              preset parameter sets
        wmr_<kind>_controller.c/.h   typed API of each controller kind of model/kinds.py
        wmr_kinds.c/.h        the kinds table: each kind's period, step, metrics and
                              typed API by row (codegen/kinds.py)
      float/wmr_float_math.h  the float build's own sin, cos and floor (codegen/float_math.py)

The comparison follows SymForce's ``compare_or_update_directory``: the file
lists and every file's bytes must match, and a difference is printed as a
unified diff with the command that updates the tree.
"""

from __future__ import annotations

import difflib
import os
import shutil
import tempfile
from pathlib import Path

from wmr_asmc.model import catalog, config, kinds

from . import api, dimensions, emit, float_math, model_hash, period, render, vectors
from . import kinds as kinds_table
from .precision import PRECISIONS

__all__ = ["REPOSITORY", "GENERATED", "UPDATE_COMMAND", "build_tree", "write_tree",
           "compare_trees"]

REPOSITORY = Path(__file__).resolve().parents[1]
GENERATED = REPOSITORY / "generated"
UPDATE_COMMAND = render.UPDATE_COMMAND


def build_tree() -> dict[str, bytes]:
    """Relative path -> bytes of every generated file."""
    built = catalog.build_all()
    files: dict[str, str] = {}
    files["README.md"] = render.banner(
        "what generated/ holds and how to rebuild it", ["template codegen/templates/README.md.j2"],
        style="markdown") + render.render(
        "README.md.j2", command=UPDATE_COMMAND, functions=list(built),
        controllers=kinds.NAMES, presets=list(config.PRESETS),
        float_math_limit=f"{float_math.FAST_LIMIT:g}")
    files["wmr_dimensions.h"] = dimensions.banner_text() + dimensions.dimensions_header()
    files["wmr_test_vectors.h"] = render.banner(
        "golden vectors (inputs, CasADi-evaluated outputs) of every Function",
        [f"Model functions: all of model.catalog.build_all(), seed {vectors.SEED}"]) \
        + vectors.vectors_header(built)
    for precision in PRECISIONS.values():
        periods = {f"wmr_{kind}_period": kind for kind in kinds.NAMES}
        for function in built.values():
            sources = (period.period_sources(periods[function.name()], function, precision)
                       if function.name() in periods
                       else emit.function_sources(function, precision))
            for name, text in sources.items():
                files[f"{precision.name}/{name}"] = text
        typed = api.common_files(precision)
        for kind in kinds.NAMES:
            typed.update(api.controller_files(kind, precision))
        typed.update(kinds_table.kinds_files(precision))
        if precision.own_math_header:
            typed[precision.own_math_header] = float_math.header(precision)
        for name, text in typed.items():
            files[f"{precision.name}/{name}"] = text
    bodies = {path: model_hash.strip_banner(text) for path, text in files.items()
              if model_hash.is_function_file(text)}
    files["wmr_version.h"] = model_hash.version_header(model_hash.model_hash(bodies))
    return {path: text.encode("utf-8") for path, text in sorted(files.items())}


def write_tree(files: dict[str, bytes], root: Path) -> None:
    """Replace ``root`` by exactly ``files`` (built beside it, then renamed)."""
    root = Path(root)
    root.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(dir=root.parent, prefix=f".{root.name}."))
    try:
        for path, data in files.items():
            target = staging / path
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
        previous = root.with_name(f".{root.name}.previous")
        if previous.exists():
            shutil.rmtree(previous)
        if root.exists():
            os.replace(root, previous)
        os.replace(staging, root)
        if previous.exists():
            shutil.rmtree(previous)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise


def read_tree(root: Path) -> dict[str, bytes]:
    root = Path(root)
    if not root.is_dir():
        return {}
    return {path.relative_to(root).as_posix(): path.read_bytes()
            for path in sorted(root.rglob("*")) if path.is_file()}


def compare_trees(expected: dict[str, bytes], root: Path) -> list[str]:
    """Differences between ``expected`` and the files under ``root`` (empty: equal).

    Each entry is a message or a unified diff."""
    actual = read_tree(root)
    problems = []
    for path in sorted(set(expected) - set(actual)):
        problems.append(f"missing: {root.name}/{path}")
    for path in sorted(set(actual) - set(expected)):
        problems.append(f"extra (not generated): {root.name}/{path}")
    for path in sorted(set(expected) & set(actual)):
        if expected[path] == actual[path]:
            continue
        diff = difflib.unified_diff(
            actual[path].decode("utf-8", "replace").splitlines(keepends=True),
            expected[path].decode("utf-8", "replace").splitlines(keepends=True),
            fromfile=f"{root.name}/{path} (on disk)", tofile=f"{root.name}/{path} (model)")
        problems.append("".join(diff))
    return problems
