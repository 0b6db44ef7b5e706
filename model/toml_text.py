"""A configuration as TOML text that :func:`model.config.from_toml` reads back
to the same :class:`model.parameters.Config` (tomllib only reads).

Every key of :data:`model.table.SECTIONS` is written, each with a comment
giving its unit and meaning, so the text is also a complete, commented
starting point for a scenario file.  Nothing here writes files.
"""

from __future__ import annotations

import math
from typing import Any

from . import table
from .parameters import Config

__all__ = ["value_text", "config_text"]

_ESCAPES = {'"': '\\"', "\\": "\\\\", "\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f",
            "\r": "\\r"}


def _string(text: str) -> str:
    out = []
    for character in text:
        if character in _ESCAPES:
            out.append(_ESCAPES[character])
        elif ord(character) < 0x20 or ord(character) == 0x7F:
            out.append(f"\\u{ord(character):04x}")
        else:
            out.append(character)
    return '"' + "".join(out) + '"'


def value_text(value: Any) -> str:
    """One TOML value: ``true``, ``5.0``, ``[1.0, 1.0]``, ``"t"``.

    Floats are written with :func:`repr`, the shortest text that reads back
    to the same double.
    """
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return _string(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(value_text(item) for item in value) + "]"
    if isinstance(value, (int, float)):
        value = float(value)
        if not math.isfinite(value):
            raise ValueError(f"{value!r}: a configuration value is always finite")
        return repr(value)
    raise TypeError(f"{value!r}: no TOML form for {type(value).__name__}")


def config_text(config: Config, header: str = "") -> str:
    """The whole configuration, one commented line per key."""
    lines = [f"# {line}" if line else "#" for line in header.splitlines()]
    lines.append(f"preset = {value_text(config.preset)}")
    for section in table.SECTIONS:
        values = getattr(config, section.name)
        lines += ["", f"# {section.doc}", f"[{section.name}]"]
        for key in section.keys:
            comment = key.doc + (f" [{key.unit}]" if key.unit else "")
            if key.note:
                comment += f"; {key.note}"
            lines.append(f"{key.name} = {value_text(getattr(values, key.name))}  # {comment}")
    return "\n".join(lines) + "\n"
