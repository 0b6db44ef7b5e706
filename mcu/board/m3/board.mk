# Cortex-M3 on QEMU mps2-an385: no FPU, the float controller in soft float
# (libgcc's __aeabi_f* helpers).
BOARD_TITLE   := Cortex-M3 (mps2-an385)
QEMU_MACHINE  := mps2-an385
QEMU_CPU      := cortex-m3
BOARD_ARCH    := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
BOARD_CPU_HZ  := 25000000
# STM32F2 / F1-XL class Cortex-M3 [Hz].
REPORT_CPU_HZ := 120000000
LLVM_TRIPLE   := thumbv7m-none-eabi
LLVM_MCPU     := cortex-m3
PRECISIONS    := float
# Cycles added per taken branch, call or return: the pipeline refill P of the
# Cortex-M3/M4 TRM instruction timing tables (1 to 3 cycles), taken as 2.
BRANCH_REFILL := 2
# Words a load/store multiple moves per cycle (TRM: LDM/STM/PUSH/POP 1 + N).
TRANSFER_WORDS_PER_CYCLE := 1
# No double-precision FPU: the float build must link no double arithmetic.
FPU_DOUBLE := no
