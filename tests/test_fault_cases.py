"""The faults a user causes, one row each: exit status, one line naming the
fault, no traceback, and what the directory holds afterwards.

Runs the CLI in this process; the life-cycle faults (kill, Ctrl-C, a full
disk at any instant) are injected by tests/test_faults.py.  About 15 s.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

import pytest

from helpers.processes import free_port
from wmr_asmc.cli import main
from wmr_asmc.util import destination, manifest

LINE = '[scenario]\ntrajectory = "line"\nduration = 0.05\n'
SWEEP = 'preset = "realistic"\n[scenario]\ntrajectory = "line"\nduration = 0.1\n'
SIMULATE = ["simulate", "--config", "{config}", "--out", "{out}", "--quiet"]
SWEEP_ONE = ["sweep", "--config", "{config}", "--runs", "1", "--workers", "1", "--out",
             "{out}", "--quiet"]


def _line(key: str) -> str:
    return LINE + f"[plant]\n{key}\n"


@dataclass
class Row:
    name: str
    argv: list[str]
    status: int
    fragment: str
    config: str | bytes | None = None


ROWS = [
    # Endless, huge or special files where a config or scheduler file belongs.
    Row("config-dev-zero", ["simulate", "--config", "/dev/zero", "--out", "{out}"], 2,
        "is a device; must be a regular file"),
    Row("config-fifo", ["simulate", "--config", "{fifo}", "--out", "{out}"], 2, "is a pipe"),
    Row("config-directory", ["simulate", "--config", "{root}", "--out", "{out}"], 2,
        "is a directory"),
    Row("config-huge", SIMULATE, 2, "must be at most 1.05 MB", LINE + "#" * 2_000_000 + "\n"),
    Row("scheduler-file-dev-zero", ["sweep", "--config", "{config}", "--out", "{out}",
                                    "--scheduler-file", "/dev/zero"], 2, "is a device", SWEEP),
    # An unset shell variable as --out.
    Row("out-empty", ["simulate", "--config", "{config}", "--out", ""], 2,
        "must name a directory", LINE),
    Row("out-blank", ["simulate", "--config", "{config}", "--out", "  "], 2,
        "must name a directory", LINE),
    # Keys the model engine would ignore.
    *[Row(f"model-ignores-{key.split()[0]}", SIMULATE, 2, "needs plant.engine = \"mujoco\"",
          _line(key))
      for key in ("friction = 0.5", "casters = 1", "wheel_mass = 0.3",
                  "patch_friction = 0.5", "bump_height = 0.02", "payload_offset = 0.01",
                  "noise_seed = 3")],
    # Bad input is exit 2 with the range, never a bug or the environment.
    Row("toml-nested-600", SIMULATE, 2, "nested too deeply",
        "a = " + "[" * 600 + "]" * 600 + "\n"),
    Row("control-rate-tiny", SIMULATE, 2, "must be >= 20 Hz",
        LINE + "[sim]\ncontrol_rate = 1e-300\n"),
    Row("dt-tiny", SIMULATE, 2, "at most 1e+10", LINE + "[sim]\ndt = 1e-300\n"),
    Row("scheduler-host-300", ["sweep", "--config", "{config}", "--out", "{out}",
                               "--scheduler", "tcp://" + "a" * 300 + ":8786"], 2,
        "host of 300 characters", SWEEP),
    Row("check-samples-huge", ["check", "--samples", "1000000000000"], 2,
        "must be a whole number in [1, 10000000]"),
    Row("workers-huge", SWEEP_ONE[:5] + ["--workers", "100000", "--out", "{out}"], 2,
        "must be a whole number in [1, 1024]", SWEEP),
    # A value of 900 kB is quoted in part.
    Row("value-long", SIMULATE, 2, "reference.x",
        '[scenario]\ntrajectory = "expression"\nduration = 0.05\n[reference]\nx = "'
        + "t" * 900_000 + '"\n'),
    # A reference that jumps (a wrapped angle), refused before any run.
    Row("reference-jumps", SIMULATE, 2, "x_r jumps by -6.28",
        '[scenario]\ntrajectory = "expression"\nduration = 2.0\n[reference]\n'
        'x = "atan2(sin(3*t), cos(3*t))"\n'),
    # A reference the controller's guard would refuse at every sample: refused at
    # validation, naming the entry and its range, not "diverged" blaming the plant.
    Row("reference-beyond-guard", SIMULATE, 2,
        "v_r is 2000 at t = 0 s; the controller accepts v_r in [-1000, 1000]",
        '[scenario]\ntrajectory = "expression"\nduration = 0.05\n[reference]\n'
        'x = "2000*t"\ny = "0*t"\n'),
    # An expression the trajectory does not use is still an expression.
    Row("unused-expression-checked", SIMULATE, 2, "reference.x = 'import os((': column 1",
        LINE + '[reference]\nx = "import os(("\n'),
    # sweep checks the duration against every rate it samples, as simulate does.
    Row("sweep-duration-not-whole-periods", SWEEP_ONE, 2,
        "scenario.duration = 0.05: must be a whole number (>= 1) of the controller periods "
        "a campaign samples (100, 200, 250, 500, 1000 Hz; 250 Hz has 0.004 s), e.g. a "
        "multiple of 0.02 s", SWEEP.replace("0.1", "0.05")),
    # Accepted: a byte-order mark, a flat sum of 42 terms.
    Row("utf8-bom", SIMULATE, 0, "", b"\xef\xbb\xbf" + LINE.encode()),
    Row("flat-sum", SIMULATE, 0, "",
        '[scenario]\ntrajectory = "expression"\nduration = 0.05\n[reference]\nx = "'
        + "+".join(["0.01*t"] * 42) + '"\n'),
    # verify: a directory that does not exist holds no run; a file is not a directory.
    Row("verify-missing", ["verify", "{root}/nothing"], 0, "no run committed here"),
    Row("verify-file", ["verify", "{config}"], 2, "not a directory", LINE),
]


def _one_line(error: str) -> None:
    assert "Traceback" not in error, error
    lines = [line for line in error.splitlines() if line.strip()]
    assert len(lines) <= 1, error
    assert all(len(line) <= 700 for line in lines), [len(line) for line in lines]


@pytest.mark.parametrize("row", ROWS, ids=[row.name for row in ROWS])
def test_fault_cases_table(row, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "line_asmc.png").write_bytes(b"a user's own figure")
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    config = tmp_path / "row.toml"
    if isinstance(row.config, bytes):
        config.write_bytes(row.config)
    elif row.config is not None:
        config.write_text(row.config)
    values = {"root": str(tmp_path), "out": str(tmp_path / "out"), "config": str(config),
              "fifo": str(fifo)}
    status = main([word.format(**values) for word in row.argv])
    error = capsys.readouterr().err
    assert status == row.status, error
    assert row.fragment in error, error
    _one_line(error)
    # Nothing written where the row was refused; the user's file untouched.
    assert (tmp_path / "line_asmc.png").read_bytes() == b"a user's own figure"
    if row.status:
        assert not (tmp_path / "out").exists()


def test_fault_cases_dask_refusal_leaves_no_directory(tmp_path, capsys):
    config = tmp_path / "sweep.toml"
    config.write_text(SWEEP)
    out = tmp_path / "fresh" / "out"
    status = main(["sweep", "--config", str(config), "--out", str(out), "--scheduler",
                   f"tcp://127.0.0.1:{free_port()}", "--connect-timeout", "2", "--quiet"])
    error = capsys.readouterr().err
    assert status == 4 and "cannot connect" in error, error
    _one_line(error)
    assert not (tmp_path / "fresh").exists()


def test_fault_cases_only_files_a_manifest_listed_are_removed(tmp_path, capsys):
    config = tmp_path / "sweep.toml"
    config.write_text(SWEEP)
    out = tmp_path / "out"
    out.mkdir()
    (out / "worst_path.png").write_bytes(b"the user's own")
    argv = ["sweep", "--config", str(config), "--runs", "1", "--workers", "1", "--out",
            str(out), "--quiet"]
    assert main(argv) == 0
    assert (out / "worst_path.png").read_bytes() == b"the user's own"
    assert "worst_path.png" in manifest.read(out)["stale"]
    # A figure an earlier run of this tool wrote (and listed) is removed with its run.
    (out / "worst_path.png").unlink()
    assert main(argv + ["--plot"]) == 0
    assert (out / "worst_path.png").is_file()
    assert main(argv) == 0
    assert not (out / "worst_path.png").exists()
    assert main(["verify", str(out)]) == 0


def test_fault_cases_leftovers_of_killed_runs_are_removed(tmp_path, capsys):
    config = tmp_path / "line.toml"
    config.write_text(LINE)
    out = tmp_path / "out"
    out.mkdir()
    (out / ".line_asmc.csv.k2j4h1.tmp").write_text("half a row")
    (out / ".wmr-asmc-stage-dead").mkdir()
    (out / ".wmr-asmc-stage-dead" / "line_asmc.csv").write_text("half")
    (out / ".notes.tmp").write_text("the user's, not ours")
    assert main(["simulate", "--config", str(config), "--out", str(out), "--quiet"]) == 0
    assert sorted(p.name for p in out.iterdir()) == [
        ".notes.tmp", "line_asmc.csv", "line_asmc_metrics.json", "manifest.json"]


@pytest.mark.parametrize("kind", ["device", "pipe"])
def test_fault_cases_endless_manifest_in_out_is_never_read(kind, tmp_path, capsys):
    """A manifest.json in --out that this tool cannot have written (a link to
    /dev/zero, a pipe) is not read on: the run goes ahead and puts its own."""
    config = tmp_path / "line.toml"
    config.write_text(LINE)
    out = tmp_path / "out"
    out.mkdir()
    if kind == "device":
        (out / "manifest.json").symlink_to("/dev/zero")
    else:
        os.mkfifo(out / "manifest.json")
    assert main(["simulate", "--config", str(config), "--out", str(out), "--quiet"]) == 0
    assert (out / "manifest.json").is_file() and not (out / "manifest.json").is_symlink()
    assert main(["verify", str(out)]) == 0


def test_fault_cases_verify_names_a_changed_file(tmp_path, capsys):
    config = tmp_path / "line.toml"
    config.write_text(LINE)
    out = tmp_path / "out"
    assert main(["simulate", "--config", str(config), "--out", str(out), "--quiet"]) == 0
    capsys.readouterr()
    assert main(["verify", str(out)]) == 0
    assert "2 files match manifest.json" in capsys.readouterr().err
    with open(out / "line_asmc_metrics.json", "a") as stream:
        stream.write(" ")
    assert main(["verify", str(out)]) == 3
    error = capsys.readouterr().err
    assert "line_asmc_metrics.json" in error and "manifest says" in error, error
    _one_line(error)
    (out / "line_asmc.csv").unlink()
    assert main(["verify", str(out)]) == 3
    assert "line_asmc.csv: missing" in capsys.readouterr().err


def test_fault_cases_commit_cut_after_its_point_is_finished(tmp_path, capsys, monkeypatch):
    """A run killed right after the commit point: verify reads the new run through
    the committed folder, and the next run puts it in place first."""
    config = tmp_path / "line.toml"
    config.write_text(LINE)
    out = tmp_path / "out"
    argv = ["simulate", "--config", str(config), "--out", str(out), "--quiet"]
    assert main(argv) == 0
    first = manifest.read(out)
    monkeypatch.setattr(destination, "_roll_forward", lambda directory: None)
    assert main(argv + ["--controller", "smc"]) == 0
    monkeypatch.undo()
    assert (out / destination.COMMIT_NAME / "manifest.json").is_file()
    assert manifest.read(out) == first                 # the old manifest still in place
    capsys.readouterr()
    assert main(["verify", str(out)]) == 0
    assert "commit was interrupted" in capsys.readouterr().err
    assert main(argv) == 0
    assert not (out / destination.COMMIT_NAME).exists()
    written = manifest.read(out)
    assert set(written["files"]) == {"line_asmc.csv", "line_asmc_metrics.json"}
    assert "line_smc.csv" in written["stale"]          # the cut run's own, finished first
    assert main(["verify", str(out)]) == 0
    assert json.loads((out / "line_smc_metrics.json").read_text())["scenario"] == "line_smc"


@pytest.mark.parametrize("kind, fragment", [
    ("device", "is a device; must be a regular file of at most 64 kB"),
    ("pipe", "is a pipe; must be a regular file of at most 64 kB"),
    ("directory", "is a directory; must be a regular file of at most 64 kB"),
    ("huge", "larger than 64 kB; must be at most that"),
    ("missing", "does not exist"),
])
def test_fault_cases_c_simulator_input_is_a_regular_file_of_sane_size(kind, fragment, tmp_path):
    """The C simulator's input file (sim/c/main.c): anything but a regular file
    of at most 64 kB is bad input (exit 2), refused at once, never read on."""
    import subprocess

    from wmr_asmc.sim import c_simulator

    path = {"device": Path("/dev/zero"), "pipe": tmp_path / "fifo", "directory": tmp_path,
            "huge": tmp_path / "huge.txt", "missing": tmp_path / "nothing"}[kind]
    if kind == "pipe":
        os.mkfifo(path)
    if kind == "huge":
        path.write_text("controller asmc\n" + "#" * 70_000)
    done = subprocess.run([str(c_simulator.build()), str(path), "--metrics-only"],
                          capture_output=True, text=True, timeout=10)
    assert done.returncode == 2, done.stderr
    assert done.stderr == f"wmr_sim: input {path}: {fragment}\n"
    assert not done.stdout


def test_fault_cases_c_simulator_refuses_a_pipe_without_opening_it(tmp_path):
    """A writer blocked opening a FIFO is released only when a reader opens it:
    still blocked after the simulator refused the FIFO, so it never opened it."""
    import subprocess
    import threading

    from wmr_asmc.sim import c_simulator

    path = tmp_path / "fifo"
    os.mkfifo(path)
    opened = threading.Event()

    def writer():
        os.close(os.open(path, os.O_WRONLY))
        opened.set()

    thread = threading.Thread(target=writer, daemon=True)
    thread.start()
    done = subprocess.run([str(c_simulator.build()), str(path), "--metrics-only"],
                          capture_output=True, text=True, timeout=10)
    assert done.returncode == 2 and "is a pipe" in done.stderr
    assert not opened.wait(0.2)
    os.close(os.open(path, os.O_RDONLY | os.O_NONBLOCK))   # release the writer
    thread.join(5)
    assert opened.is_set()


def test_fault_cases_c_simulator_batch_says_why_when_its_parent_is_gone():
    """--batch with a PARENT_PID that is not (any more) its parent runs nothing
    and says so in one line."""
    import subprocess

    from wmr_asmc.sim import c_simulator

    gone = 1 if os.getpid() != 1 else 2      # init: never the parent of this child
    done = subprocess.run([str(c_simulator.build()), "--batch", "0.1", str(gone)],
                          input="", capture_output=True, text=True, timeout=10)
    assert done.returncode == 1 and not done.stdout
    assert done.stderr == (f"wmr_sim: --batch: parent process {gone} has already exited; "
                           "nothing to run for\n")


C_PROGRAM = r"""
#include <math.h>
#include <stdio.h>
#include "wmr_asmc_controller.h"

int main(void)
{
    wmr_real parameters[WMR_NP_CONTROLLER];
    wmr_asmc_controller controller;
    const wmr_real cases[4][2] = {{0, 0}, {-1, 0}, {0, -1e-9}, {NAN, 0}};
    int index;
    wmr_controller_zero_output(NULL);
    if (wmr_parameters_paper(parameters) != WMR_STATUS_OK) {
        return 9;
    }
    for (index = 0; index < 4; ++index) {
        printf("%d\n", (int)wmr_asmc_controller_init(&controller, parameters, cases[index]));
    }
    return 0;
}
"""


@pytest.mark.parametrize("precision", ["double", "float"])
def test_fault_cases_c_api_null_output_and_negative_gamma0(precision, tmp_path):
    """zero_output(NULL) is a no-op (under UBSan/ASan); init refuses a Gamma_hat(0)
    the config refuses (negative: out of range, NaN: not finite)."""
    import subprocess

    from wmr_asmc.model import config

    generated = Path(__file__).resolve().parent.parent / "generated" / precision
    (tmp_path / "main.c").write_text(C_PROGRAM)
    binary = tmp_path / "program"
    subprocess.run(["clang", "-std=c99", "-Wall", "-Werror", "-g", f"-I{generated}",
                    "-fsanitize=address,undefined", "-fno-sanitize-recover=all",
                    str(tmp_path / "main.c"),
                    *[str(generated / name) for name in ("wmr_asmc_controller.c",
                                                          "wmr_controller.c")],
                    "-lm", "-o", str(binary)], check=True)
    done = subprocess.run([str(binary)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["0", "2", "2", "1"]
    # The same values through the config: the negative ones refused there too.
    for gamma in ([-1.0, 0.0], [0.0, -1e-9]):
        with pytest.raises(config.ConfigError, match="adaptive.gamma0"):
            config.from_toml(f"[adaptive]\ngamma0 = {gamma}\n")
