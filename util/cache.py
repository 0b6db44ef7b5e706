"""Where compiled artefacts (rollout libraries, the C simulator) are kept.

``$WMR_ASMC_CACHE`` if set, else ``$XDG_CACHE_HOME/wmr-asmc``, else
``~/.cache/wmr-asmc``.  Everything in it is keyed by the hash of its sources
or rebuilt by ``make`` when a source is newer, so deleting it only costs a
rebuild; an installed package never writes into its own folder.
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["cache_directory"]


def cache_directory() -> Path:
    """``$WMR_ASMC_CACHE``, else ``$XDG_CACHE_HOME/wmr-asmc``, else ``~/.cache/wmr-asmc``."""
    if os.environ.get("WMR_ASMC_CACHE"):
        return Path(os.environ["WMR_ASMC_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "wmr-asmc"
