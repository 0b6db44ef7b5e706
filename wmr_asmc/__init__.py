"""Command-line front end of wmr-asmc (``wmr-asmc VERB ...``)."""

__all__ = ["cli"]
