"""Symbolic model of the robot, motors, references and controllers (CasADi).

Builds Functions only: no files are written and nothing is built at import.
:mod:`sampling` evaluates its Functions to find the sampled-data period limit,
which ``simulate`` warns with and ``check`` confirms.
"""

__all__ = ["entries", "table", "names", "parameters", "config", "functions", "limits",
           "toml_text", "docs", "closed_loop", "sampling"]
