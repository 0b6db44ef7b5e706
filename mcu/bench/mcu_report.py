#!/usr/bin/env python3
"""MCU figures of the generated float ASMC controller on the Cortex-M4F
(QEMU mps2-an386, -icount shift=0: retired instructions, not cycles).

Prints instructions per ASMC step (typed API, raw CasADi step, hand-written
float step, the hand-written step behind a hand-written guard with the typed
API's semantics, and the guards alone) on the
inputs of recorded closed-loop "eight" runs, then flash, RAM and stack of the
closed-loop firmware, and the controller's own code size, then one verdict
per target of issue 5. Run from the repository root:
.venv/bin/python mcu/bench/mcu_report.py (bench/mcu_report.py runs it for
`make bench`). Exit status 1 if the instruction budget (<= 1200 per typed
step, <= 1.1x the hand-written guarded step: both check all 40 inputs and the
outputs every sample) or the no-double check is missed, so it can gate CI."""
from __future__ import annotations

import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MCU = ROOT / "mcu"

from wmr_asmc.mcu.pil import closed_loop_io
from wmr_asmc.mcu.pil import replay_io
from wmr_asmc.model.config import scenario  # noqa: E402

BUDGET_INSN = 1200
BUDGET_RATIO = 1.1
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


def main():
    sh("make", "-s", "pil")
    build = MCU / "build"
    ok = True
    typed, ratios, raw_ratios, unguarded_ratios = {}, {}, {}, {}
    mismatches = 0
    with tempfile.TemporaryDirectory() as folder:
        print("== instructions per ASMC step (mean, max over every 60th sample of a 60 s eight)")
        for preset in ("paper", "realistic"):
            config = scenario("eight", controller="asmc", preset=preset).with_values(
                sim={"control_rate": 1000.0})
            path = Path(folder) / f"{preset}.bin"
            replay_io.write_inputs(path, config.controller_vector(), replay_io.record_inputs(config))
            text = sh("./run.sh", str(build / "step_bench.elf"), str(path), "60")
            means = {}
            labels = {"typed": "typed API (guarded)",
                      "handwritten_guarded": "hand-written guarded",
                      "raw": "raw generated",
                      "handwritten": "hand-written",
                      "typed_fast_guard": "typed guard alone",
                      "handwritten_guard": "hand-written guard alone",
                      "guard": "check_inputs alone"}
            for name, label in labels.items():
                line = re.search(rf"^{name}_insn_mean=(\d+) max=(\d+) min=(\d+)", text, re.M)
                means[name] = int(line.group(1))
                print(f"  {preset:9s} {label:24s} mean {line.group(1):>5s}  max {line.group(2):>5s}"
                      f"  min {line.group(3):>5s}")
            mismatches += int(value(text, "status_mismatches"))
            typed[preset] = means["typed"]
            ratios[preset] = means["typed"] / means["handwritten_guarded"]
            unguarded_ratios[preset] = means["typed"] / means["handwritten"]
            raw_ratios[preset] = means["raw"] / means["handwritten"]
            print(f"  {preset:9s} typed / hand-written guarded = {ratios[preset]:.2f}"
                  f" (like for like; statuses differ on {value(text, 'status_mismatches')} of"
                  f" {value(text, 'records_measured')} samples)")
            print(f"  {preset:9s} unguarded: raw / hand-written = {raw_ratios[preset]:.2f}"
                  f"   (typed / hand-written unguarded = {unguarded_ratios[preset]:.2f}, unlike work)")

        print("== closed-loop firmware (control task + typed ASMC + generated float plant), eight")
        config = scenario("eight", controller="asmc", preset="realistic").with_values(
            sim={"control_rate": 1000.0})
        closed_loop_io.write_config(Path(folder) / "cfg.bin", config)
        run = sh("./run.sh", str(build / "pil_closed_loop.elf"), str(Path(folder) / "cfg.bin"),
                 str(Path(folder) / "log.bin"))
    elf = build / "pil_closed_loop.elf"
    size = {l.split()[0]: int(l.split()[1]) for l in sh("arm-none-eabi-size", "-A", str(elf)).splitlines()
            if l.startswith(".")}
    print(f"  flash {size['.text'] + size.get('.ARM.exidx', 0) + size['.data']} B"
          f"   RAM {size['.data'] + size['.bss']} B static + {size['.stack']} B stack reserved, no heap")
    print(f"  stack high-water (painted, full 60 s run) {value(run, 'stack_used_bytes')} B")
    print(f"  worst sample, tick to actuation (quantised to 40) {value(run, 'worst_sample_insn_quantised')}"
          f" instructions; overruns {value(run, 'overruns')}")
    controller = symbol_bytes(elf, r"^wmr_(asmc|controller)")
    libm = symbol_bytes(elf, r"^(sinf|cosf|atan2f|fmaxf|fminf|__ieee754_(rem_pio2f|atan2f)|__kernel_(sinf|cosf|rem_pio2f))$")
    print(f"  controller code: generated step + typed API {controller} B, float libm it uses {libm} B")
    static = sh("python3", "./stack_graph.py", "--root", "reset_c", "--isr", "SysTick_Handler",
                "--isr", "HardFault_Handler", "--indirect", "sense", "--indirect", "advance",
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

    print("== budget (issue 5), typed float ASMC step on the Cortex-M4F")
    met = {"insn": max(typed.values()) <= BUDGET_INSN,
           "ratio": max(ratios.values()) <= BUDGET_RATIO and mismatches == 0,
           "flash": controller + libm <= BUDGET_FLASH,
           "double": nodouble.returncode == 0}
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
    ok = met["insn"] and met["ratio"] and met["double"]
    print(f"== budget (<= {BUDGET_INSN} instructions and <= {BUDGET_RATIO}x hand-written guarded,"
          f" no double): {verdict(ok)}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
