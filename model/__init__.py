"""Symbolic model of the robot, motors, references and controllers (CasADi).

Builds Functions only: no files are written and nothing is built at import.
"""

__all__ = ["entries", "table", "names", "parameters", "config", "functions", "limits",
           "toml_text", "docs"]
