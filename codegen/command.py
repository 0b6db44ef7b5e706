"""``python -m codegen [--check] [--output DIR]``: write or verify generated/.

Without ``--check`` the tree is written (atomically replaced).  With
``--check`` it is regenerated into a temporary directory and compared with
``DIR`` file by file; any missing, extra or different file is printed (as a
unified diff) with the command that updates it, and the exit status is 1.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from wmr_asmc.codegen import tree

__all__ = ["main"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m codegen", description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="fail with a diff if DIR is not what the model generates")
    parser.add_argument("--output", type=Path, default=tree.GENERATED,
                        help="the generated tree (default: %(default)s)")
    args = parser.parse_args(argv)
    files = tree.build_tree()
    if not args.check:
        tree.write_tree(files, args.output)
        print(f"codegen: wrote {len(files)} files to {args.output}", file=sys.stderr)
        return 0
    with tempfile.TemporaryDirectory() as folder:
        fresh = Path(folder) / args.output.name
        tree.write_tree(files, fresh)
        problems = tree.compare_trees(tree.read_tree(fresh), args.output)
    if not problems:
        print(f"codegen: {args.output} is up to date ({len(files)} files)", file=sys.stderr)
        return 0
    for problem in problems:
        sys.stdout.write(problem if problem.endswith("\n") else problem + "\n")
    update = tree.UPDATE_COMMAND + ("" if args.output == tree.GENERATED
                                    else f" --output {args.output}")
    print(f"codegen: {args.output} is stale ({len(problems)} files differ); "
          f"update it with `{update}`", file=sys.stderr)
    return 1


