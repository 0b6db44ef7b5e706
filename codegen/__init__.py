"""Generated C of the symbolic model: ``python -m codegen`` writes ``generated/``.

See :mod:`codegen.tree` for the layout, :mod:`codegen.emit` for the float
rewrite, :mod:`codegen.api` for the typed controller API and
:mod:`codegen.vectors` for the golden vectors.
"""

__all__ = ["api", "descriptions", "dimensions", "emit", "tree", "vectors"]
