"""Frama-C EVA proves the typed C API free of run-time errors (docs/verification.md).

Every public function (init, reset, step, check_inputs, zero_output, the
presets) of every controller kind codegen knows, in both precisions, over
every input the guard admits: 0 alarms, every ACSL postcondition proved, every
path (success, fault) reached.  And the proof is not vacuous: a step broken
on purpose (a division by a parameter that may be 0, an index one past the
end) fails with EVA's alarm at the broken line.
"""

from __future__ import annotations

import json
import re
import shutil

import pytest

from wmr_asmc.codegen.tree import GENERATED
from wmr_asmc.model import limits, names
from wmr_asmc.model.controller import CONTROLLERS
from wmr_asmc.verify import command, run
from wmr_asmc.verify.driver import ENTRY_POINTS


def test_verify_eva_every_function_of_every_kind_and_precision_is_proved(eva_checks):
    assert {(c.kind, c.precision, c.function) for c in eva_checks} == {
        (kind, precision, function) for kind in CONTROLLERS
        for precision in ("double", "float") for function in ENTRY_POINTS}
    failures = [f"{c.kind} {c.precision} {c.function}: " + "; ".join(c.problems)
                for c in eva_checks if c.problems]
    assert not failures, "\n".join(failures)
    # Each function's properties were checked, not merely absent.
    assert all(c.verdict.total > 0 and c.verdict.statements[0] > 0 for c in eva_checks)


def _parameter_argument(name: str) -> str:
    """The typed step's read of parameter ``name`` (its inline step's argument)."""
    return f"parameters[{names.CONTROLLER_PARAMETERS.index(name)}]"


def _divide_by_voltage_limit(text: str) -> tuple[str, str]:
    # V_max is accepted down to 0 (no limit): dividing by it is a real error.
    low, _, low_open = limits.INPUT_LIMITS["parameters"][
        names.CONTROLLER_PARAMETERS.index("voltage_limit")]
    assert low == 0 and not low_open
    division = re.search(r"^  const (\w+) (v\d+)=\((v\d+)/(v\d+)\);$", text, re.M)
    broken = (f"  const {division.group(1)} {division.group(2)}=({division.group(3)}/"
              f"{_parameter_argument('voltage_limit')});")
    return text[:division.start()] + broken + text[division.end():], broken.strip()


def _read_past_the_pose(text: str) -> tuple[str, str]:
    # pose has WMR_NPOSE elements: index WMR_NPOSE is one past the end.
    read = re.search(rf"^  const (\w+) (v\d+)=pose\[{len(names.POSE) - 1}\];$", text, re.M)
    broken = f"  const {read.group(1)} {read.group(2)}=pose[{len(names.POSE)}];"
    return text[:read.start()] + broken + text[read.end():], broken.strip()


@pytest.mark.parametrize("mutation", [_divide_by_voltage_limit, _read_past_the_pose],
                         ids=["division_by_zero_parameter", "index_off_by_one"])
def test_verify_eva_broken_step_fails_with_the_alarm_at_its_line(tmp_path, mutation):
    generated = tmp_path / "generated"
    shutil.copytree(GENERATED, generated)
    # The typed step's own file: it holds the step's statements inline.
    step = generated / "float" / "wmr_asmc_controller.c"
    text, broken = mutation(step.read_text())
    step.write_text(text)
    line = text[:text.index(broken)].count("\n") + 1
    check = run.check("asmc", "float", "step", tmp_path, generated)
    assert check.problems
    assert any(alarm.startswith(f"{step}:{line}:") for alarm in check.verdict.alarms), \
        (line, check.verdict.alarms)


def test_verify_eva_command_prints_the_summary_and_writes_strict_json(tmp_path, capsys):
    results = tmp_path / "verification.json"
    status = command.main(["--kinds", CONTROLLERS[0], "--precisions", "float",
                           "--functions", "zero_output", "--results", str(results)])
    printed = capsys.readouterr().out
    assert status == 0, printed
    assert re.search(rf"^{CONTROLLERS[0]} +float +zero_output +0 +(\d+)/\1 .*proved$",
                     printed, re.M), printed
    data = json.loads(results.read_text(), parse_constant=lambda name: pytest.fail(name))
    assert [(c["function"], c["alarms"], c["proved"]) for c in data["checks"]] == [
        ("zero_output", 0, True)]
    assert "Frama-C" in printed and data["versions"]["frama_c"]
    assert command.main(["--kinds", "no_such_kind"]) == 2
