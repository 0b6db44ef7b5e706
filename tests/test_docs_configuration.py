"""docs/configuration.md is the table's own text (stale -> fail), names every key
with its range, and neither it nor the README points outside the repository."""

from __future__ import annotations

import re
from pathlib import Path

from wmr_asmc import docs
from wmr_asmc.model import config, table
from wmr_asmc.model.docs import configuration_reference

ROOT = Path(__file__).resolve().parent.parent


def test_docs_configuration_file_is_current():
    on_disk = (ROOT / "docs" / "configuration.md").read_text(encoding="utf-8")
    assert on_disk == configuration_reference(), \
        "docs/configuration.md is stale: run `python -m wmr_asmc.docs`"


def test_docs_configuration_check_fails_on_a_stale_file(tmp_path, capsys):
    stale = tmp_path / "configuration.md"
    stale.write_text(configuration_reference().replace("(0, 10000] |", "(0, 1] |", 1))
    assert docs.main(["--out", str(stale), "--check"]) == 1
    assert "(0, 1] |" in capsys.readouterr().out
    assert docs.main(["--out", str(stale)]) == 0
    assert docs.main(["--out", str(stale), "--check"]) == 0


def test_docs_configuration_rows_match_the_loader():
    """Each key's row shows the range the loader's error message shows."""
    text = configuration_reference()
    for section, (_, fields) in config.SCHEMA.items():
        for name, field in fields.items():
            rows = [line for line in text.splitlines()
                    if line.startswith(f"| `{section}.{name}` |")]
            row = rows[-1] if rows else None      # the "Keys" table comes last
            assert row is not None, f"{section}.{name} missing from the reference"
            if field.kind in ("real", "pair", "triple"):
                allowed = row.rstrip(" |").split(" | ")[-1]
                shown = re.search(r"[\[(]-?[0-9.e+]+, [0-9.e+]+[\])]", allowed)
                assert shown and shown.group(0) in field.describe(), (row, field.describe())
    for preset in table.PRESET_NAMES:
        assert f"| {preset} " in text or f" {preset} |" in text


def test_docs_readme_and_docs_stay_inside_the_repository():
    for path in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        text = path.read_text(encoding="utf-8")
        assert "shared/" not in text, f"{path.name} points outside the repository"
        assert "spec section" not in text, f"{path.name} cites a document users do not have"
    assert "docs/configuration.md" in (ROOT / "README.md").read_text(encoding="utf-8")
