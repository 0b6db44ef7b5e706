"""``wmr-asmc --version``: the package, CasADi and the generated code it runs.

The generated-code hash is the SHA-256 over every file of ``generated/`` (the
checkout's, or the installed package data): each file's path relative to
``generated/``, a NUL byte, its bytes, in the byte order of the paths.  Two installs
print the same hash exactly when they compile the same generated C.
"""

from __future__ import annotations

import hashlib
from importlib import metadata
from pathlib import Path

__all__ = ["generated_hash", "version_text"]

#: Suffixes of the generated sources (other files of the package, such as
#: Python bytecode, are not part of the generated code).
_SOURCES = (".c", ".h", ".md")


def _generated_directory() -> Path:
    """``generated/`` beside the package folders: the checkout's or the installed one."""
    from wmr_asmc import model

    return Path(model.__file__).resolve().parent.parent / "generated"


def generated_hash() -> str:
    """Hex SHA-256 over the files of ``generated/`` (see the module docstring)."""
    root = _generated_directory()
    files = sorted((path.relative_to(root).as_posix(), path) for path in root.rglob("*")
                   if path.is_file() and path.suffix in _SOURCES)
    if not files:
        raise FileNotFoundError(f"{root}: no generated code")
    digest = hashlib.sha256()
    for name, path in files:
        digest.update(name.encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()


def _version(distribution: str) -> str:
    try:
        return metadata.version(distribution)
    except metadata.PackageNotFoundError:
        return "not installed"


def version_text() -> str:
    """Three lines: package version, CasADi version, generated-code hash."""
    return (f"wmr-asmc {_version('wmr-asmc')}\n"
            f"CasADi {_version('casadi')}\n"
            f"generated code sha256 {generated_hash()} "
            "(over every file of generated/: relative path, NUL, bytes, in path order)")
