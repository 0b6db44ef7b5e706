"""``manifest.json``: what one run wrote into its output directory, written last.

Fields: ``command`` (the argument list), ``version`` (of wmr-asmc), the
verb's own fields (``config``: the effective configuration, ``seed``,
``status``, ...), ``files`` (each file this run wrote, relative name ->
``{"sha256", "bytes"}``) and ``stale`` (files in the directory that neither
this run wrote: left alone, but named so they are not taken for this run's
output).  Files of this run's own family (the exact names the same verb
and scenario write in some mode) that this run did not write, e.g. the PNG of
an earlier run with ``--plot``, are removed: they would describe another run.  Hidden files (the lock,
temporary files) and sub-directories (a replay's own folder) are not outputs
of the directory's run.  The manifest is the last file written: a directory
whose manifest is missing or lists other sizes was interrupted.
"""

from __future__ import annotations

import hashlib
import json
from importlib import metadata
from pathlib import Path

from .files import write_json

__all__ = ["NAME", "close_directory", "read", "version", "sha256"]

NAME = "manifest.json"


def version() -> str:
    """The installed wmr-asmc version."""
    try:
        return metadata.version("wmr-asmc")
    except metadata.PackageNotFoundError:
        return "unknown"


def sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def read(directory: Path) -> dict | None:
    """The manifest of ``directory``, or None (missing or unreadable)."""
    try:
        value = json.loads((Path(directory) / NAME).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return value if isinstance(value, dict) else None


def close_directory(directory: Path, written: list[str], family: list[str],
                    command: list[str], fields: dict) -> Path:
    """Remove the files of ``family`` this run did not write; write the manifest."""
    directory = Path(directory)
    for name in family:
        candidate = directory / name
        if name not in written and candidate.is_file():
            candidate.unlink()
    present = sorted(entry.name for entry in directory.iterdir()
                     if entry.is_file() and not entry.name.startswith("."))
    stale = [name for name in present if name not in written and name != NAME]
    files = {name: {"sha256": sha256(directory / name), "bytes": (directory / name).stat().st_size}
             for name in written}
    content = {"command": list(command), "version": version(), **fields,
               "files": files, "stale": stale}
    path = directory / NAME
    write_json(path, content)
    return path
