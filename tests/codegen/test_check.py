"""``python -m codegen --check``: generated/ is current, and staleness is caught."""

from __future__ import annotations

import shutil
import subprocess
import sys

import casadi as ca
import pytest

from wmr_asmc.codegen import tree

PYTHON = sys.executable


def run_codegen(*arguments):
    return subprocess.run([PYTHON, "-m", "codegen", *map(str, arguments)], capture_output=True,
                          text=True, cwd=tree.REPOSITORY)


@pytest.fixture(scope="module")
def built():
    return tree.build_tree()


def test_codegen_check_passes_on_the_committed_tree():
    done = run_codegen("--check")
    assert done.returncode == 0, done.stdout + done.stderr


def test_codegen_check_fails_on_a_hand_edit_and_passes_after_regeneration(tmp_path):
    copy = tmp_path / "generated"
    shutil.copytree(tree.GENERATED, copy)
    edited = copy / "float" / "wmr_asmc_step.c"
    text = edited.read_text()
    # the first assignment of the body, whatever the model makes it
    line = next(row for row in text.split("\n") if row.startswith("  const ") and row.endswith(";"))
    edited.write_text(text.replace(line, line[:-1] + " + 1.f;", 1))
    done = run_codegen("--check", "--output", copy)
    assert done.returncode == 1
    # A unified diff of the edited file, and the command that fixes it.
    assert "--- generated/float/wmr_asmc_step.c (on disk)" in done.stdout
    assert f"-{line[:-1]} + 1.f;" in done.stdout and f"+{line}" in done.stdout
    assert f"python -m codegen --output {copy}" in done.stderr
    assert run_codegen("--output", copy).returncode == 0
    done = run_codegen("--check", "--output", copy)
    assert done.returncode == 0, done.stdout


def test_codegen_check_reports_extra_and_missing_files(tmp_path):
    copy = tmp_path / "generated"
    shutil.copytree(tree.GENERATED, copy)
    (copy / "double" / "wmr_kinematics.h").unlink()
    (copy / "double" / "notes.txt").write_text("mine\n")
    done = run_codegen("--check", "--output", copy)
    assert done.returncode == 1
    assert "missing: generated/double/wmr_kinematics.h" in done.stdout
    assert "extra (not generated): generated/double/notes.txt" in done.stdout


def test_codegen_tree_is_byte_reproducible(built):
    assert tree.build_tree() == built


def test_codegen_every_file_has_the_banner_and_no_absolute_path(built):
    checkout = str(tree.REPOSITORY).encode()
    for path, data in built.items():
        head = data[:600].decode()
        assert "DO NOT EDIT" in head and "python -m codegen" in head, path
        assert f"CasADi {ca.__version__}" in head, path
        assert checkout not in data, path
    for name, function in __import__("wmr_asmc.model.catalog", fromlist=["x"]).build_all().items():
        for precision in ("double", "float"):
            head = built[f"{precision}/{name}.c"][:600].decode()
            assert f"Model function: {name} " in head
            # One name end to end: the file defines the C symbol of the Function.
            assert f" {name}(const casadi_real** arg" in built[f"{precision}/{name}.c"].decode()


def test_codegen_dimensions_header_follows_model_names(built):
    from wmr_asmc.model import names

    header = built["wmr_dimensions.h"].decode()
    assert f"#define WMR_NZ {len(names.CONTROLLER_STATE)}\n" in header
    assert f"#define WMR_NP_CONTROLLER {len(names.CONTROLLER_PARAMETERS)}\n" in header
    assert f"WMR_CONTROLLER_PARAMETER_MASS = {names.CONTROLLER_PARAMETERS.index('mass')}," in header
    assert f"WMR_PLANT_STATE_THETA = {names.PLANT_STATE.index('theta')}," in header
    assert f"WMR_REFERENCE_V_R = {names.REFERENCE.index('v_r')}," in header
    assert f"WMR_CSV_GAMMA1 = {names.CSV_COLUMNS.index('gamma1')}," in header
