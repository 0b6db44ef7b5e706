"""Jinja2 rendering of the C (and Markdown) text under ``codegen/templates/``.

All generated text that is not CasADi's own comes from a template file there;
Python only gathers the values (names, limits, bit patterns).  Undefined
template variables are errors, so a renamed value cannot leave a hole in the C.
"""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import jinja2

from .precision import Precision

__all__ = ["TEMPLATES", "UPDATE_COMMAND", "render", "banner"]

TEMPLATES = Path(__file__).resolve().parent / "templates"
#: The command that rewrites generated/, as every banner states it.
UPDATE_COMMAND = "python -m codegen"

_ENVIRONMENT = jinja2.Environment(
    loader=jinja2.FileSystemLoader(str(TEMPLATES)), undefined=jinja2.StrictUndefined,
    keep_trailing_newline=True, trim_blocks=True, lstrip_blocks=True, autoescape=False)


def render(template: str, **values) -> str:
    """Text of ``codegen/templates/<template>`` filled with ``values``."""
    return _ENVIRONMENT.get_template(template).render(**values)


def banner(contents: str, sources: list[str], precision: Precision | None = None,
           style: str = "c") -> str:
    """The do-not-edit banner every generated file starts with.

    Parameters
    ----------
    contents
        What the file holds, one line.
    sources
        Where it comes from (model Functions, model modules, the template);
        lines after the first are printed as continuations.
    precision
        The build, for files of ``generated/<precision>/``; None if shared.
    style
        ``"c"`` (a C comment) or ``"markdown"`` (an HTML comment).
    """
    return render("banner.j2", contents=contents, sources=sources, precision=precision,
                  style=style, command=UPDATE_COMMAND, casadi_version=ca.__version__)
