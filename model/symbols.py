"""Named symbolic vectors: one CasADi SX column per name list."""

from __future__ import annotations

import casadi as ca

__all__ = ["vector", "unpack"]


def vector(label: str, entries: list[str]) -> ca.SX:
    """A symbolic column vector with one element per entry of ``entries``."""
    return ca.SX.sym(label, len(entries))


def unpack(column: ca.SX, entries: list[str]) -> dict[str, ca.SX]:
    """Name -> element of a column built with :func:`vector` from ``entries``."""
    if column.numel() != len(entries):
        raise ValueError(f"vector has {column.numel()} elements, names have {len(entries)}")
    return {name: column[index] for index, name in enumerate(entries)}
