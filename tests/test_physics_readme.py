"""The README's MuJoCo block is what ``python -m wmr_asmc.physics_report`` writes today."""

from __future__ import annotations

from helpers.physics_runs import simulate_any
from wmr_asmc import physics_report
from wmr_asmc.util import readme_blocks as readme


def test_physics_readme_mujoco_block_is_current():
    text = readme.README.read_text(encoding="utf-8")
    content = physics_report.block(simulate=simulate_any)
    assert readme.replace_block(text, physics_report.BLOCK, content) == text, \
        "README MuJoCo block is stale: run `.venv/bin/python -m wmr_asmc.physics_report`"
