"""Small utilities every layer may use: atomic file writes, README blocks,
argument types.  They import nothing from the rest of the project."""

__all__ = ["arguments", "files", "readme_blocks"]
