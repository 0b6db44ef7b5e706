"""Cortex-M4F cost of the typed float ASMC step, for ``make bench``: runs mcu/bench/mcu_report.py.

It prints each step's instructions and estimated cycles (the function alone), flash,
RAM, stack, the table of every Cortex-M target and one verdict per budget (<= 1200
instructions and <= 1500 estimated cycles per typed step, <= 1.1x the hand-written
guarded float step).
This wrapper exits 0 on a missed budget, like the other bench scripts, so
``make bench`` still runs the rest; mcu/bench/mcu_report.py itself exits 1 then,
for a CI gate.
"""
import runpy
import sys
from pathlib import Path

REPORT = Path(__file__).resolve().parents[1] / "mcu" / "bench" / "mcu_report.py"

if __name__ == "__main__":
    try:
        runpy.run_path(str(REPORT), run_name="__main__")
    except SystemExit as done:
        sys.exit(0 if done.code in (0, 1) else done.code)   # 1 = budget missed, printed
