"""Closed-loop simulation: Python (CasADi rollouts) and the thin C simulator."""

__all__ = ["simulate", "metrics", "output"]
