"""README blocks written from the tools' own output, so the README cannot
drift from what the commands report.

A block sits between ``<!-- NAME:start -->`` and ``<!-- NAME:end -->``.

    .venv/bin/python -m sim.readme          # Table 1 (wmr-asmc table1, paper preset)
    .venv/bin/python -m stability.readme    # stability findings (wmr-asmc check)
    .venv/bin/python bench/sweep_default.py --readme   # the default campaign
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .output import atomic_write_text

__all__ = ["README", "replace_block", "write_block", "main"]

README = Path(__file__).resolve().parent.parent / "README.md"


def replace_block(text: str, name: str, content: str) -> str:
    """``text`` with the block ``name`` replaced by ``content``."""
    start_marker, end_marker = f"<!-- {name}:start -->", f"<!-- {name}:end -->"
    start, end = text.find(start_marker), text.find(end_marker)
    if start < 0 or end < start:
        raise ValueError(f"README has no {start_marker} ... {end_marker} block")
    return text[:start + len(start_marker)] + "\n" + content.strip() + "\n" + text[end:]


def write_block(name: str, content: str, readme: Path = README) -> None:
    """Replace block ``name`` of ``readme`` in place (atomically)."""
    atomic_write_text(readme, replace_block(readme.read_text(encoding="utf-8"), name, content))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m sim.readme",
                                     description="write Table 1 into README.md")
    parser.add_argument("--readme", type=Path, default=README)
    args = parser.parse_args(argv)
    from . import metrics, table1

    runs = table1.reproduce("paper")
    measured = {case: metrics.tracking_metrics(run.table) for case, run in runs.items()}
    write_block("table1", table1.format_table(measured), args.readme)
    print(args.readme)
    return 0


if __name__ == "__main__":
    sys.exit(main())
