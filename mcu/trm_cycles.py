"""Cycle counts of the cycle_loops firmware's loops, derived by hand from the
Cortex-M4 Technical Reference Manual (ARM DDI 0439B, table 3-1 "Cortex-M4
instruction set summary" and table 7-1 "FPU instruction set"), not from any
estimator: the yardstick cycle_estimate.py is checked against.

Each loop is ``movs r0, #100`` (1), 100 iterations of its body, ``subs`` (1)
and ``bne`` (taken 1 + P 99 times, not taken 1 once), then ``bx lr``
(1 + P), with the pipeline refill P taken as 2 (the TRM gives 1 to 3).
"""
from __future__ import annotations

__all__ = ["EXPECTED_CYCLES", "ITERATIONS", "REFILL", "loop_cycles"]

ITERATIONS = 100
REFILL = 2


def loop_cycles(body: int, setup: int = 0) -> int:
    """Cycles of one loop whose body (without subs/bne) takes ``body`` cycles."""
    branch = (ITERATIONS - 1) * (1 + REFILL) + 1
    return setup + 1 + ITERATIONS * (body + 1) + branch + (1 + REFILL)


#: cycle_loops function -> TRM cycles, entry to return.
EXPECTED_CYCLES = {
    # 16 x ADDS/EORS/LSLS/ORR: 1 each.
    "loop_alu": loop_cycles(16),
    # LDR of the buffer's address (2), then 8 independent LDR: neighbouring
    # loads pipeline, N + 1 = 9.
    "loop_load": loop_cycles(8 + 1, setup=2),
    # 8 MUL (1) and 8 MLA (2).
    "loop_multiply": loop_cycles(8 * 1 + 8 * 2),
    # 8 VADD.F32 and 8 VMUL.F32, independent: 1 each.
    "loop_fpu": loop_cycles(16),
    # VDIV.F32 and VSQRT.F32 on one dependency chain: 14 each.
    "loop_divide": loop_cycles(4 * 14),
    # PUSH {r0, lr} (1 + 2), BL (1 + P), PUSH {r4, lr} (1 + 2), ADDS (1),
    # POP {r4, pc} (1 + 2 + P), POP {r0, lr} (1 + 2).
    "loop_call": loop_cycles(3 + (1 + REFILL) + 3 + 1 + (3 + REFILL) + 3),
    # PUSH/POP of 4 registers (1 + 4 each), LDR literal (2), STM and LDM of
    # 3 registers (1 + 3 each).
    "loop_multiple": loop_cycles(5 + 5 + 2 + 4 + 4),
}
