# Cortex-M33 on QEMU mps2-an505 (SSE-200), single-precision FPU, running in
# the Secure state it resets into (no TrustZone split: the SAU is off, so all
# memory is Secure and the MPCs' reset state allows Secure access).
BOARD_TITLE   := Cortex-M33 (mps2-an505)
QEMU_MACHINE  := mps2-an505
QEMU_CPU      := cortex-m33
BOARD_ARCH    := -mcpu=cortex-m33 -mthumb -mfpu=fpv5-sp-d16 -mfloat-abi=hard
BOARD_CPU_HZ  := 20000000
# STM32U5 / L5 class Cortex-M33 [Hz].
REPORT_CPU_HZ := 160000000
LLVM_TRIPLE   := thumbv8m.main-none-eabihf
LLVM_MCPU     := cortex-m33
PRECISIONS    := float
# Cycles added per taken branch, call or return: ARM publishes no cycle
# table for the M33; taken as the M4's 2 (its pipeline is 3 stages too).
BRANCH_REFILL := 2
# Words a load/store multiple moves per cycle (TRM: LDM/STM/PUSH/POP 1 + N).
TRANSFER_WORDS_PER_CYCLE := 1
# No double-precision FPU: the float build must link no double arithmetic.
FPU_DOUBLE := no
