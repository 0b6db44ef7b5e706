# Cortex-M7 on QEMU mps2-an500. QEMU's cortex-m7 reports a double-precision
# FPU (MVFR0 double-precision field 2), so the double build runs on it in
# hardware as well as the float build.
BOARD_TITLE   := Cortex-M7 (mps2-an500)
QEMU_MACHINE  := mps2-an500
QEMU_CPU      := cortex-m7
BOARD_ARCH    := -mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard
BOARD_CPU_HZ  := 25000000
# STM32F7 / H7 class Cortex-M7 [Hz].
REPORT_CPU_HZ := 216000000
LLVM_TRIPLE   := thumbv7em-none-eabihf
LLVM_MCPU     := cortex-m7
PRECISIONS    := float double
# Cycles added per taken branch, call or return: the M7 predicts branches
# (branch target address cache), so a warm, predicted taken branch costs no
# refill; a mispredicted one costs several cycles, which this does not see.
BRANCH_REFILL := 0
# Words a load/store multiple moves per cycle: the M7's 64-bit data path.
TRANSFER_WORDS_PER_CYCLE := 2
# A double-precision FPU: double runs in hardware, and newlib's float libm
# for it (sinf, cosf) computes in double, so the no-double check does not apply.
FPU_DOUBLE := yes
