# Cortex-M4F on QEMU mps2-an386: single-precision FPU (FPv4-SP-D16).
BOARD_TITLE   := Cortex-M4F (mps2-an386)
QEMU_MACHINE  := mps2-an386
QEMU_CPU      := cortex-m4
BOARD_ARCH    := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
# The board's core clock as QEMU models it (SysTick CLKSOURCE=1 counts it) [Hz].
BOARD_CPU_HZ  := 25000000
# A real part's clock, for the microseconds and CPU load of the report [Hz]:
# the STM32F407 class, 168 MHz.
REPORT_CPU_HZ := 168000000
LLVM_TRIPLE   := thumbv7em-none-eabihf
LLVM_MCPU     := cortex-m4
PRECISIONS    := float
# Cycles added per taken branch, call or return: the pipeline refill P of the
# Cortex-M3/M4 TRM instruction timing tables (1 to 3 cycles), taken as 2.
BRANCH_REFILL := 2
# Words a load/store multiple moves per cycle (TRM: LDM/STM/PUSH/POP 1 + N).
TRANSFER_WORDS_PER_CYCLE := 1
# No double-precision FPU: the float build must link no double arithmetic.
FPU_DOUBLE := no
