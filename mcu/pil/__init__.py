"""Processor-in-the-loop host side: the replay and closed-loop file formats."""
