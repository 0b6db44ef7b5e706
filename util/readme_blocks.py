"""README blocks written from the tools' own output, so the README cannot
drift from what the commands report.

A block sits between ``<!-- NAME:start -->`` and ``<!-- NAME:end -->``.
"""

from __future__ import annotations

from pathlib import Path

from .files import atomic_write_text

__all__ = ["README", "replace_block", "write_block"]

#: The checkout's README (the blocks are written by developer commands).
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
