"""Generated C of the symbolic model: ``python -m codegen`` writes ``generated/``.

See :mod:`codegen.tree` for the layout, :mod:`codegen.emit` for the CasADi
post-processing and the float rewrite, :mod:`codegen.float_math` for the
float build's own sine, cosine and floor, :mod:`codegen.api` for the typed
controller API, :mod:`codegen.model_hash` for the version header and the model
hash and :mod:`codegen.vectors` for the golden vectors.  All C text that is
not CasADi's own lives in ``codegen/templates/`` (Jinja2, :mod:`codegen.render`);
:mod:`codegen.precision` and :mod:`codegen.controllers` describe, as data,
what differs between the double and float builds and between the SMC and ASMC.
"""

__all__ = ["api", "controllers", "descriptions", "dimensions", "emit", "float_math", "precision",
           "render", "tree", "vectors", "version"]
