"""Helpers shared by tests (never import another test module)."""
