"""README blocks written by the tools (sim/readme.py) match what the tools say now."""

from __future__ import annotations

import pytest

from wmr_asmc.sim import metrics, table1
from wmr_asmc.util import readme_blocks as readme


def test_readme_replace_block_replaces_only_between_markers():
    text = "a\n<!-- t:start -->\nold\n<!-- t:end -->\nb\n"
    assert readme.replace_block(text, "t", "new") == "a\n<!-- t:start -->\nnew\n<!-- t:end -->\nb\n"
    with pytest.raises(ValueError, match="no <!-- u:start -->"):
        readme.replace_block(text, "u", "new")


def test_readme_table1_block_is_current():
    """The Table 1 in README.md is what `wmr-asmc table1` prints today
    (regenerate with `python -m wmr_asmc.sim.readme`)."""
    runs = table1.reproduce("paper")
    table = table1.format_table({case: metrics.tracking_metrics(run.table)
                                 for case, run in runs.items()})
    text = readme.README.read_text(encoding="utf-8")
    assert readme.replace_block(text, "table1", table) == text, \
        "README Table 1 is stale: run `.venv/bin/python -m wmr_asmc.sim.readme`"
