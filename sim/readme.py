"""``python -m wmr_asmc.sim.readme``: write Table 1 (paper preset) into the README.

The other README blocks: ``python -m wmr_asmc.stability.readme`` (stability
findings), ``python bench/sweep_default.py --readme`` (the default campaign).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from wmr_asmc.util.readme_blocks import README, write_block

__all__ = ["main"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m wmr_asmc.sim.readme",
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
