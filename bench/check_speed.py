"""Wall time of the full ``wmr-asmc check`` (target: under 60 s on this machine).

Run::

    .venv/bin/python bench/check_speed.py

Prints the end-to-end time of the CLI (a fresh process: imports, CasADi
Function construction, sampling, IPOPT, bisections, simulations) and, in
process, the time of each claim, so a slow claim is visible.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TARGET = 60.0


def main() -> int:
    from wmr_asmc.model import config as configuration
    from wmr_asmc.stability import report

    start = time.perf_counter()
    completed = subprocess.run([sys.executable, "-m", "wmr_asmc", "check", "--json"],
                               cwd=ROOT, capture_output=True, text=True, check=True)
    total = time.perf_counter() - start
    verdicts = {r["claim"]: r["verdict"] for r in json.loads(completed.stdout)}

    config = configuration.from_mapping({})
    print(f"{'claim':<18} {'verdict':<7} {'seconds':>8}")
    for claim in report.ALL_CLAIMS:
        begin = time.perf_counter()
        result, = report.run_check(config, only=[claim])
        print(f"{claim:<18} {result['verdict']:<7} {time.perf_counter() - begin:8.2f}")
    print(f"full `wmr-asmc check` (fresh process): {total:.2f} s, target < {TARGET:g} s: "
          f"{'met' if total < TARGET else 'NOT met'}")
    print("verdicts:", verdicts)
    return 0


if __name__ == "__main__":
    sys.exit(main())
