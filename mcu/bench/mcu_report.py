#!/usr/bin/env python3
"""MCU figures of the generated float ASMC controller on the Cortex-M4F
(QEMU mps2-an386), each step counted alone, entry to return.

Prints, on the inputs of recorded closed-loop "eight" runs, the instructions
(QEMU's executed-block trace) and estimated cycles (cycle_estimate.py) of the
typed API step, the raw CasADi step, the hand-written float step and the
hand-written step behind a hand-written guard with the typed API's semantics;
then flash, RAM and stack of the closed-loop firmware and the controller's
own code size; then the target table of every board (target_table.py) and
one verdict per budget. Run from the repository root:
.venv/bin/python mcu/bench/mcu_report.py (bench/mcu_report.py runs it for
`make bench`). Exit status 1 if a budget in the exit status (<= 1200
instructions per typed step, <= 1.1x the hand-written guarded step, <= 1500
estimated cycles worst case, no double) is missed, so it can gate CI."""
from __future__ import annotations

import re
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
MCU = ROOT / "mcu"

from wmr_asmc.mcu import cycle_estimate, target_table
from wmr_asmc.mcu.pil import closed_loop_io
from wmr_asmc.mcu.pil import replay_io
from wmr_asmc.mcu.target_table import STEP
from wmr_asmc.model import kinds
from wmr_asmc.model.config import scenario  # noqa: E402

BUDGET_INSN = 1200
BUDGET_RATIO = 1.1
BUDGET_CYCLES = 1500  # estimated worst case per typed step: < 1 % CPU at 1 kHz, 168 MHz
BUDGET_STACK = 512
BUDGET_FLASH = 8 * 1024  # controller code including the float libm it pulls in [B]


def sh(*cmd, cwd=MCU):
    proc = subprocess.run(list(cmd), cwd=cwd, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stdout}{proc.stderr}")
    return proc.stdout


def value(text, key):
    return re.search(rf"^{key}=(\S+)", text, re.M).group(1)


def symbol_bytes(elf, pattern):
    total = 0
    for line in sh("arm-none-eabi-nm", "-S", str(elf)).splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[2] in "tTrR" and re.search(pattern, parts[3]):
            total += int(parts[1], 16)
    return total


def traced_means(elf, replay, folder):
    """Mean and worst instructions of each step alone (entry to return) over
    the replay, and the statuses of the typed and guarded hand-written steps."""
    target = cycle_estimate.board("m4f")
    program = cycle_estimate.Program(elf, target)
    figures, statuses = {}, {}
    for name, mode, function in (("typed", "", STEP), ("raw", "raw", "wmr_asmc_step"),
                                 ("handwritten", "handwritten", "hw_asmc_step"),
                                 ("handwritten_guarded", "handwritten_guarded",
                                  "hw_asmc_guarded_step")):
        paths = target_table.traced_paths(program, elf, function, [replay], folder,
                                          *([mode] if mode else []))
        costs = cycle_estimate.estimate_calls(program, paths)
        figures[name] = (statistics.mean(c.instructions for c in costs),
                         max(c.instructions for c in costs),
                         statistics.mean(c.cycles for c in costs), max(c.cycles for c in costs))
        if name in ("typed", "handwritten_guarded"):
            statuses[name] = replay_io.read_outputs(folder / "trace.out")["status"]
    return figures, int(np.sum(statuses["typed"] != statuses["handwritten_guarded"]))


def main():
    sh("make", "-s", "pil")
    build = MCU / "build"
    ok = True
    typed, ratios, raw_ratios, unguarded_ratios, typed_cycles = {}, {}, {}, {}, {}
    mismatches = 0
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        print("== each step alone, entry to return (QEMU block trace; cycles: llvm-mca"
              " estimate), every 60th sample of a 60 s eight")
        for preset in ("paper", "realistic"):
            config = scenario("eight", controller="asmc", preset=preset).with_values(
                sim={"control_rate": 1000.0})
            path = folder / f"{preset}.bin"
            replay_io.write_inputs(path, config.controller_vector(),
                                   replay_io.record_inputs(config)[::60])
            figures, differ = traced_means(build / "pil_replay.elf", path, folder)
            labels = {"typed": "typed API (guarded)",
                      "handwritten_guarded": "hand-written guarded",
                      "raw": "raw generated",
                      "handwritten": "hand-written"}
            for name, label in labels.items():
                mean, worst, cycles, cycles_worst = figures[name]
                print(f"  {preset:9s} {label:22s} instructions mean {mean:6.0f}  max {worst:5d}"
                      f"   est. cycles mean {cycles:6.0f}  max {cycles_worst:5d}")
            mismatches += differ
            means = {name: figures[name][0] for name in labels}
            typed[preset] = round(means["typed"])
            typed_cycles[preset] = figures["typed"][3]
            ratios[preset] = means["typed"] / means["handwritten_guarded"]
            unguarded_ratios[preset] = means["typed"] / means["handwritten"]
            raw_ratios[preset] = means["raw"] / means["handwritten"]
            print(f"  {preset:9s} typed / hand-written guarded = {ratios[preset]:.2f}"
                  f" (like for like; statuses differ on {differ} samples)")
            print(f"  {preset:9s} unguarded: raw / hand-written = {raw_ratios[preset]:.2f}"
                  f"   (typed / hand-written unguarded = {unguarded_ratios[preset]:.2f}, unlike work)")

        print("== closed-loop firmware (the generated float ASMC period: controller sample and"
              " plant), eight")
        config = scenario("eight", controller="asmc", preset="realistic").with_values(
            sim={"control_rate": 1000.0})
        closed_loop_io.write_config(folder / "cfg.bin", config)
        run = sh("./run.sh", str(build / "pil_closed_loop.elf"), str(folder / "cfg.bin"),
                 str(folder / "log.bin"))
    elf = build / "pil_closed_loop.elf"
    size = {l.split()[0]: int(l.split()[1]) for l in sh("arm-none-eabi-size", "-A", str(elf)).splitlines()
            if l.startswith(".")}
    print(f"  flash {size['.text'] + size.get('.ARM.exidx', 0) + size['.data']} B"
          f"   RAM {size['.data'] + size['.bss']} B static + {size['.stack']} B stack reserved, no heap")
    print(f"  stack high-water (painted, full 60 s run) {value(run, 'stack_used_bytes')} B")
    print(f"  worst sample, tick to actuation (quantised to 40) {value(run, 'worst_sample_insn_quantised')}"
          f" instructions; overruns {value(run, 'overruns')}")
    # The controller's code is measured in the replay firmware, which links the
    # typed API alone: the closed-loop firmware also links the generated plant
    # and period Functions, which a robot's firmware does not carry.
    replay_elf = build / "pil_replay.elf"
    # The typed API (its step holds the generated statements inline); the raw
    # entry point wmr_asmc_step, linked for the "raw" mode, is not part of it.
    controller = symbol_bytes(replay_elf, r"^wmr_(asmc_controller|controller|limits)")
    libm = symbol_bytes(replay_elf, r"^(sinf|cosf|atan2f|fmaxf|fminf|__ieee754_(rem_pio2f|atan2f)|__kernel_(sinf|cosf|rem_pio2f))$")
    print(f"  controller code: typed API with the generated step {controller} B, float libm it uses {libm} B")
    # Indirect calls: the HAL's world hooks and the kinds table's period rows
    # (the bound takes the worst of them at every indirect call).
    periods = [argument for name in kinds.NAMES for argument in ("--indirect", f"wmr_{name}_period")]
    static = sh("python3", "./stack_graph.py", "--root", "reset_c", "--isr", "SysTick_Handler",
                "--isr", "HardFault_Handler", "--indirect", "sense", "--indirect", "advance",
                *periods,
                *[str(p.with_suffix(".ci")) for p in map(Path, re.findall(
                    r"^LOAD (\S+\.o)$", (build / "pil_closed_loop.map").read_text(), re.M))])
    print("  " + static.replace("\n", "\n  ").rstrip())
    # The controller's own share: the deepest path below its step (the fault
    # path included), apart from the firmware's main, task and HAL frames.
    below_step = sh("python3", "./stack_graph.py", "--root", "wmr_asmc_controller_step",
                    *[str(p.with_suffix(".ci")) for p in map(Path, re.findall(
                        r"^LOAD (\S+\.o)$", (build / "pil_closed_loop.map").read_text(), re.M))])
    controller_stack = int(re.search(r"stack_static_worst_bytes=(\d+)", below_step).group(1))
    unknown = re.search(r"stack_static_unknown\(counted 0\)=(\S*)", below_step)
    print(f"  controller stack (static bound below wmr_asmc_controller_step): {controller_stack} B"
          f" + the float libm frames ({unknown.group(1) if unknown else 'none'}, not built with"
          f" -fstack-usage)")
    nodouble = subprocess.run(["./check_no_double.sh", str(elf)], cwd=MCU, capture_output=True, text=True)
    print("  " + nodouble.stdout.strip().splitlines()[0])

    def verdict(met):
        return "MET" if met else "NOT MET"

    def per_preset(values, form):
        return ", ".join(f"{preset} {form.format(value)}" for preset, value in values.items())

    print("== every target (python -m wmr_asmc.mcu.target_table)")
    print(sh(sys.executable, "-m", "wmr_asmc.mcu.target_table"), end="")
    print("== budgets, typed float ASMC step on the Cortex-M4F")
    met = {"insn": max(typed.values()) <= BUDGET_INSN,
           "ratio": max(ratios.values()) <= BUDGET_RATIO and mismatches == 0,
           "flash": controller + libm <= BUDGET_FLASH,
           "double": nodouble.returncode == 0,
           "cycles": max(typed_cycles.values()) <= BUDGET_CYCLES}
    print(f"  mean instructions per typed step <= {BUDGET_INSN}: "
          f"{per_preset(typed, '{}')}: {verdict(met['insn'])}")
    print(f"  typed step <= {BUDGET_RATIO}x the hand-written guarded float step (same guard"
          f" semantics, same statuses): {per_preset(ratios, '{:.2f}x')}: {verdict(met['ratio'])}")
    print(f"    (without any guard, raw generated / hand-written: "
          f"{per_preset(raw_ratios, '{:.2f}x')}; typed / unguarded hand-written, unlike work: "
          f"{per_preset(unguarded_ratios, '{:.2f}x')})")
    print(f"  controller flash incl. its float libm <= {BUDGET_FLASH} B: {controller + libm} B:"
          f" {verdict(met['flash'])} (not part of the exit status)")
    print(f"  controller stack <= {BUDGET_STACK} B: {controller_stack} B + libm frames:"
          f" {verdict(controller_stack <= BUDGET_STACK)} (whole firmware, painted: see above;"
          f" not part of the exit status)")
    print(f"  no double arithmetic linked: {verdict(met['double'])}")
    print(f"  estimated worst-case cycles per typed step <= {BUDGET_CYCLES}"
          f" (< 1 % CPU at 1 kHz at 168 MHz): {per_preset(typed_cycles, '{}')}:"
          f" {verdict(met['cycles'])}")
    ok = met["insn"] and met["ratio"] and met["double"] and met["cycles"]
    print(f"== budget (<= {BUDGET_INSN} instructions, <= {BUDGET_RATIO}x hand-written guarded,"
          f" <= {BUDGET_CYCLES} cycles, no double): {verdict(ok)}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
