"""The numbers every verb gave before the closed loop became model Functions.

tests/data/before/ was recorded with the hand-written loops (its README.md
and record.sh say how); here the same commands run on the generated period
and metrics Functions.  What must hold, and why where it is not the bits:

* simulate CSVs (line, eight, payload, both controllers): bit-identical
  (sha256 of the file) once theta_e is wrapped as it was then: the law now
  wraps the measured theta_r - theta by theta_e + 2 pi floor((pi - theta_e)
  / (2 pi)) and a turn back where rounding left it outside (-pi, pi], where
  it took atan2(sin, cos).  The test takes theta_r from the
  model's reference Function (the value the law saw, before the CSV made it
  continuous) and theta from the CSV, and applies atan2(sin, cos) with the
  same libm (Python's math); the two wraps differ by a few ulps of the
  whole turns removed (checked too);
* runs whose voltage limit clips (eight-realistic, the realistic 40-run
  sweep): every recorded number within 1e-12 (mixed relative/absolute; the
  runs differ by about one ulp).  A clipped wheel's torque is now the forward
  motor model at its clipped voltage, no longer the commanded torque plus a
  correction of two terms each as large as the unclipped demand (which could
  overflow float): the same value, rounded differently;
* the 40-run sweep's runs.csv: the recorded columns (later columns extend it);
* ``check --json``: the same verdicts and worst values for every claim whose
  objective is unchanged (theorem1 leads with its s = 0 point since);
* the metrics of simulate and Table 1: within 1e-12 relative (+1e-15
  absolute).  They were numpy means (pairwise summation) of theta_e wrapped
  by mod(theta_e + pi, 2 pi) - pi; they are now the running sums of
  wmr_metrics_update, which the C simulator, the campaign and the firmware
  share, over theta_e wrapped as the law wraps it (model/tracking.py).  The
  mod form carries an absolute error of up to ulp(pi) = 4.4e-16, which
  dominates for the small final errors (7.3e-13 relative on the eight's
  final error, 1e-4 rad); the sums differ by a few ulps over 60,001 terms.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest

from wmr_asmc.cli import main
from wmr_asmc.model import config as configuration
from wmr_asmc.model import names, reference
from wmr_asmc.sim import metrics, paper_table
from wmr_asmc.sim.simulate import simulate
from wmr_asmc.util import files

BEFORE = Path(__file__).parent / "data" / "before"
RELATIVE, ABSOLUTE = 1e-12, 1e-15
SIMULATED = json.loads((BEFORE / "simulate.json").read_text())


def _close(value: float, recorded: float) -> bool:
    return abs(value - recorded) <= RELATIVE * abs(recorded) + ABSOLUTE


def _numbers_close(line: str, recorded: str) -> bool:
    """Same fields, numbers within RELATIVE of max(|recorded|, 1), text identical."""
    fields, wanted = line.split(","), recorded.split(",")
    if len(fields) != len(wanted):
        return False
    for field, want in zip(fields, wanted):
        try:
            value, number = float(field), float(want)
        except ValueError:
            if field != want:
                return False
            continue
        if abs(value - number) > RELATIVE * max(abs(number), 1.0):
            return False
    return True


def _wrapped_as_recorded(config, data: np.ndarray) -> np.ndarray:
    """``data`` with its theta_e column wrapped by atan2(sin, cos), as recorded."""
    columns = {name: names.CSV_COLUMNS.index(name) for name in ("t", "theta", "theta_e")}
    trajectory = reference.build_named(config.scenario.trajectory).map(len(data))
    raw = np.asarray(trajectory(data[:, columns["t"]].reshape(1, -1)))[2]
    unwrapped = raw - data[:, columns["theta"]]
    recorded = np.array([math.atan2(math.sin(v), math.cos(v)) for v in unwrapped])
    wrapped = data[:, columns["theta_e"]]
    assert np.all((wrapped > -math.pi) & (wrapped <= math.pi))
    turns = np.abs(np.round((unwrapped - wrapped) / (2 * math.pi)))
    assert np.all(np.abs(recorded - wrapped) <= 4 * np.spacing(2 * math.pi * np.maximum(turns, 1)))
    copy = data.copy()
    copy[:, columns["theta_e"]] = recorded
    return copy


@pytest.mark.parametrize("case", sorted(SIMULATED))
def test_same_numbers_simulate_csv_and_metrics(case, tmp_path):
    scenario, controller = case.split("/")
    recorded = SIMULATED[case]
    config = configuration.scenario(scenario, controller)
    run = simulate(config)
    path = tmp_path / "run.csv"
    files.write_csv(path, names.CSV_COLUMNS, _wrapped_as_recorded(config, run.data))
    raw = path.read_bytes()
    lines = raw.decode().splitlines()
    assert lines[0].split(",") == recorded["columns"]
    assert len(lines) - 1 == recorded["rows"]
    clipped = config.motor.voltage_limit > 0
    for index, text in recorded["sampled_rows"].items():
        if clipped:
            assert _numbers_close(lines[1 + int(index)], text), f"{case}: row {index}"
        else:
            assert lines[1 + int(index)] == text, f"{case}: row {index}"
    if not clipped:
        assert hashlib.sha256(raw).hexdigest() == recorded["sha256"]
    values = metrics.tracking_metrics(run.table)
    # Metrics are extended (rms), never renamed: every recorded one is still there.
    assert set(recorded["metrics"]) <= set(values)
    for name, number in recorded["metrics"].items():
        assert _close(values[name], number), f"{case}: {name} {values[name]!r} vs {number!r}"


@pytest.mark.parametrize("preset", ["paper", "realistic"])
def test_same_numbers_table1(preset):
    # What `table1 --out` writes to table1.json, without its figures.
    runs = paper_table.reproduce(preset)
    want = json.loads((BEFORE / f"table1_{preset}.json").read_text())
    # Kinds are extended, never renamed: the recorded cases keep their order,
    # a kind added since (the PI baseline) has rows of its own.
    recorded = [(row["trajectory"], row["controller"]) for row in want]
    assert [case for case in runs if case in recorded] == recorded
    for row in want:
        case = (row["trajectory"], row["controller"])
        assert row["paper"] == paper_table.PAPER_TABLE1[case]
        values = metrics.tracking_metrics(runs[case].table)
        assert set(row["metrics"]) <= set(values)
        for name, number in row["metrics"].items():
            assert _close(values[name], number), (case, name, values[name], number)


def test_same_numbers_sweep_runs_csv(tmp_path):
    config = Path(__file__).parent.parent / "bench" / "sweep_eight.toml"
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        assert main(["sweep", "--config", str(config), "--runs", "40", "--seed", "7",
                     "--out", str(tmp_path), "--quiet"]) == 0
    # Columns are extended (rms at the end), never renamed: the recorded columns
    # are a prefix of every line, byte for byte.
    new = (tmp_path / "runs.csv").read_text().splitlines()
    old = (BEFORE / "sweep40_runs.csv").read_text().splitlines()
    # A kind added since runs on the same worlds in rows of its own.
    column = old[0].split(",").index("controller")
    kinds = {line.split(",")[column] for line in old[1:]}
    new = new[:1] + [line for line in new[1:] if line.split(",")[column] in kinds]
    assert len(new) == len(old)
    width = len(old[0].split(","))
    assert new[0].split(",")[:width] == old[0].split(",")
    for line, recorded in zip(new[1:], old[1:]):      # bench/sweep_eight.toml clips V
        assert _numbers_close(",".join(line.split(",")[:width]), recorded), recorded


def test_same_numbers_check_json():
    output = io.StringIO()
    with contextlib.redirect_stdout(output):
        main(["check", "--json"])
    results = {r["claim"]: r for r in json.loads(output.getvalue())}
    recorded = {r["claim"]: r for r in json.loads((BEFORE / "check.json").read_text())}
    # Claims and fields are extended, never renamed.  The claims whose
    # objective is unchanged keep their verdicts and worst values (a PASS may
    # have become PROVED); theorem1 now leads with the s = 0 point, whose
    # value the recorded run gave under holds_under.on_surface_s_zero.
    assert set(recorded) <= set(results)
    for name, old in recorded.items():
        new = results[name]
        assert set(old) - {"holds_under", "margin"} <= set(new), name
        if name == "theorem1":
            # Now looked for at v_r >= v_min > 0 (the recorded run allowed v_r = 0): the
            # same point (theta_e = pi/2) less (k3/k2) v_min.
            from wmr_asmc.model import config as configuration
            from wmr_asmc.stability.claims import THEOREM_V_R
            k = configuration.from_mapping({}).kinematic
            assert new["verdict"] == "FAIL"
            assert _close(new["worst_value"],
                          old["holds_under"]["on_surface_s_zero"]["worst_value"]
                          - k.k3 / k.k2 * THEOREM_V_R[0])
            continue
        assert new["verdict"] in ((old["verdict"], "PROVED") if old["verdict"] == "PASS"
                                  else (old["verdict"],)), name
        assert _close(new["worst_value"], old["worst_value"]), name
