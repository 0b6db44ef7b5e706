# Cortex-M55 on QEMU mps3-an547 (SSE-300), FPU with double precision (and
# MVE, switched off (+nomve): GCC would vectorise a few loops with it, and
# the LLVM scheduling model cannot time MVE), Secure state as at reset.
BOARD_TITLE   := Cortex-M55 (mps3-an547)
QEMU_MACHINE  := mps3-an547
QEMU_CPU      := cortex-m55
BOARD_ARCH    := -mcpu=cortex-m55+nomve -mthumb -mfloat-abi=hard
BOARD_CPU_HZ  := 32000000
# Alif Ensemble class Cortex-M55 [Hz].
REPORT_CPU_HZ := 160000000
LLVM_TRIPLE   := thumbv8.1m.main-none-eabihf
LLVM_MCPU     := cortex-m55
PRECISIONS    := float
# Cycles added per taken branch, call or return: ARM publishes no cycle
# table for the M55 (4 stages, with a small branch cache); taken as the M4's 2.
BRANCH_REFILL := 2
# Words a load/store multiple moves per cycle (TRM: LDM/STM/PUSH/POP 1 + N).
TRANSFER_WORDS_PER_CYCLE := 1
# A double-precision FPU: double runs in hardware, and newlib's float libm
# for it (sinf, cosf) computes in double, so the no-double check does not apply.
FPU_DOUBLE := yes
