"""Branch and bound in interval arithmetic: a proof that f <= tolerance over a box.

The box of a claim is split until every piece has a rigorous upper bound
(:meth:`stability.interval.IntervalFunction.upper_bound`) at or below the
tolerance: then the claim is PROVED over the whole box.  A piece whose centre
has a certified value above the tolerance is a counterexample (its enclosure's
lower end exceeds the tolerance, so no rounding can explain it).  Otherwise
the search stops at its time or box budget, undecided.

A piece is split in half along the variable with the largest mean-value term
|df/dx_i| r_i, the one that contributes most to the overestimate.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .interval import IntervalFunction
from .search import Box

__all__ = ["Outcome", "prove", "METHOD"]

METHOD = ("interval branch and bound over the CasADi SX graph, outward rounding, "
          "mean-value form with the reverse-mode gradient")


@dataclass
class Outcome:
    """What the branch and bound established."""

    status: str                       #: "proved", "counterexample" or "undecided"
    boxes: int = 0                    #: boxes evaluated
    proved_boxes: int = 0             #: leaves whose bound closed
    depth: int = 0                    #: deepest split
    seconds: float = 0.0
    open_boxes: int = 0               #: left when the budget ran out
    largest_bound: float = float("nan")   #: largest upper bound among the open boxes
    counterexample: np.ndarray | None = None
    enclosure: tuple | None = None    #: certified [lo, hi] of f at the counterexample
    details: dict = field(default_factory=dict)

    def certificate(self, box: Box, tolerance: float) -> dict | None:
        """The JSON ``certificate`` of a proved claim, else None."""
        if self.status != "proved":
            return None
        return {"method": METHOD, "box": box.describe(), "tolerance": tolerance,
                "boxes": self.boxes, "proved_boxes": self.proved_boxes, "depth": self.depth,
                "seconds": round(self.seconds, 3)}

    def summary(self) -> dict:
        """JSON form of the attempt, whatever its status."""
        out = {"status": self.status, "boxes": self.boxes, "proved_boxes": self.proved_boxes,
               "depth": self.depth, "seconds": round(self.seconds, 3),
               "open_boxes": self.open_boxes}
        if self.status == "undecided":
            out["largest_open_bound"] = self.largest_bound
        if self.counterexample is not None:
            out["counterexample_enclosure"] = list(self.enclosure)
        return out


def prove(evaluator: IntervalFunction, box: Box, gamma_star, tolerance: float,
          max_boxes: int = 100_000, seconds: float = 60.0, batch: int = 4096,
          max_depth: int = 200) -> Outcome:
    """Try to prove max over ``box`` of f <= ``tolerance``.

    The budget is ``max_boxes`` evaluated boxes, so the outcome does not
    depend on the machine's load; ``seconds`` is only a safety stop.
    """
    start = time.perf_counter()
    pieces = box.sub_boxes()
    lower = np.stack([p[0] for p in pieces], axis=1)
    upper = np.stack([p[1] for p in pieces], axis=1)
    depth = np.zeros(lower.shape[1], dtype=int)
    outcome = Outcome("undecided")
    while lower.shape[1]:
        elapsed = time.perf_counter() - start
        if elapsed > seconds or outcome.boxes + min(batch, lower.shape[1]) > max_boxes:
            break
        take = min(batch, lower.shape[1])
        # Depth first on the newest pieces keeps the queue small.
        lo, hi, level = lower[:, -take:], upper[:, -take:], depth[-take:]
        lower, upper, depth = lower[:, :-take], upper[:, :-take], depth[:-take]
        bound, terms = evaluator.upper_bound(lo, hi, gamma_star)
        outcome.boxes += take
        closed = bound <= tolerance
        outcome.proved_boxes += int(closed.sum())
        outcome.depth = max(outcome.depth, int(level.max()))
        open_ = ~closed
        if not open_.any():
            continue
        lo, hi, level, terms = lo[:, open_], hi[:, open_], level[open_], terms[open_]
        centre = lo + (hi - lo) / 2
        centre_lo, centre_hi = evaluator.enclose(centre, centre, gamma_star)
        found = np.flatnonzero(centre_lo > tolerance)
        if found.size:
            best = found[np.argmax(centre_lo[found])]
            outcome.status = "counterexample"
            outcome.counterexample = centre[:, best].copy()
            outcome.enclosure = (float(centre_lo[best]), float(centre_hi[best]))
            outcome.seconds = time.perf_counter() - start
            return outcome
        if level.max() >= max_depth:
            lower = np.concatenate([lower, lo], axis=1)
            upper = np.concatenate([upper, hi], axis=1)
            depth = np.concatenate([depth, level])
            break
        # Split along the variable with the largest mean-value term; a
        # variable of zero width (fixed) has a zero term and is never chosen.
        width = hi - lo
        score = np.where(width.T > 0, terms + 1e-300 * width.T, -1.0)
        axis = np.argmax(score, axis=1)
        columns = np.arange(lo.shape[1])
        middle = centre[axis, columns]
        left_hi, right_lo = hi.copy(), lo.copy()
        left_hi[axis, columns] = middle
        right_lo[axis, columns] = middle
        lower = np.concatenate([lower, lo, right_lo], axis=1)
        upper = np.concatenate([upper, left_hi, hi], axis=1)
        depth = np.concatenate([depth, level + 1, level + 1])
    outcome.seconds = time.perf_counter() - start
    outcome.open_boxes = int(lower.shape[1])
    if outcome.open_boxes == 0:
        outcome.status = "proved"
    else:
        bound, _ = evaluator.upper_bound(lower[:, :batch], upper[:, :batch], gamma_star)
        outcome.largest_bound = float(np.max(bound))
    return outcome
