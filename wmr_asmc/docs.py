"""``python -m wmr_asmc.docs [--check]``: write ``docs/configuration.md`` from the table.

The text is :func:`wmr_asmc.model.docs.configuration_reference`; ``--check``
writes nothing and fails (status 1) with a unified diff when the file is
stale, as ``python -m codegen --check`` does for ``generated/``.
"""

from __future__ import annotations

import argparse
import difflib
import sys
from pathlib import Path

from wmr_asmc.model.docs import configuration_reference
from wmr_asmc.util.files import atomic_write_text

__all__ = ["CONFIGURATION", "main"]

#: The checkout's configuration reference.
CONFIGURATION = Path(__file__).resolve().parent.parent / "docs" / "configuration.md"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m wmr_asmc.docs",
                                     description="write docs/configuration.md from model/table.py")
    parser.add_argument("--out", type=Path, default=CONFIGURATION)
    parser.add_argument("--check", action="store_true",
                        help="fail with a diff if the file is stale; write nothing")
    args = parser.parse_args(argv)
    text = configuration_reference()
    if args.check:
        current = args.out.read_text(encoding="utf-8") if args.out.exists() else ""
        if current == text:
            print(f"{args.out}: up to date")
            return 0
        sys.stdout.writelines(difflib.unified_diff(
            current.splitlines(keepends=True), text.splitlines(keepends=True),
            f"{args.out} (on disk)", f"{args.out} (model/table.py)"))
        print(f"{args.out} is stale; update it with `python -m wmr_asmc.docs`", file=sys.stderr)
        return 1
    atomic_write_text(args.out, text)
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
