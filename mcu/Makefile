# Bare-metal Cortex-M firmware for QEMU's MPS2/MPS3 boards, plus an x86 build
# of the same application code. One source tree; the board (memory map,
# clock, architecture flags, QEMU machine) comes from board/$(TARGET)/ and the
# controller precision from PRECISION. `make help` lists the targets.

TARGET       ?= m4f
ifeq ($(wildcard board/$(TARGET)/board.mk),)
$(error TARGET=$(TARGET) has no board/$(TARGET)/board.mk (one of: $(notdir $(wildcard board/*))))
endif
include board/$(TARGET)/board.mk
PRECISION    ?= $(firstword $(PRECISIONS))
ifeq ($(filter $(PRECISION),$(PRECISIONS)),)
$(error PRECISION=$(PRECISION) is not built for TARGET=$(TARGET) (one of: $(PRECISIONS)))
endif
# The Cortex-M4F float build keeps the historical build/; every other
# target and precision gets its own folder.
ifeq ($(TARGET)-$(PRECISION),m4f-float)
BUILD        ?= build
else
BUILD        ?= build/$(TARGET)-$(PRECISION)
endif
ICOUNT_SHIFT ?= 0
QEMU_TIMEOUT ?= 60

CC      := arm-none-eabi-gcc
SIZE    := arm-none-eabi-size
NM      := arm-none-eabi-nm
HOSTCC  ?= gcc

ARCH    := $(BOARD_ARCH)
WARN    := -Wall -Wextra -Wdouble-promotion -Werror=double-promotion
CFLAGS  := $(ARCH) -O2 -g -std=c11 -ffunction-sections -fdata-sections \
           -fstack-usage -fcallgraph-info=su -fsingle-precision-constant \
           $(WARN) -DMCU_TARGET -DMCU_ICOUNT_SHIFT=$(ICOUNT_SHIFT) \
           -DMCU_CPU_HZ=$(BOARD_CPU_HZ)u -I. -MMD -MP
# nano newlib for memcpy/strlen and float libm only; no crt0 (startup.c is
# ours), no nosys/rdimon (semihosting.c is ours), and no _sbrk anywhere so a
# stray malloc fails at link time.
LDFLAGS := $(ARCH) -L board/$(TARGET) -T mcu.ld -nostartfiles --specs=nano.specs -Wl,--gc-sections
LDLIBS  := -lm

HOSTCFLAGS := -O2 -g -std=c11 -Wall -Wextra -Wdouble-promotion \
              -fsingle-precision-constant -I.

CORE_SRC := startup.c semihosting.c hostio_semihost.c print.c stack.c \
            hal_qemu.c cycles.c
CORE_OBJ := $(CORE_SRC:%.c=$(BUILD)/%.o)
APPS     := pi_demo cycles_test double_demo file_echo faults cycle_loops
ELFS     := $(APPS:%=$(BUILD)/%.elf)
# Firmware that must pass check_no_double.sh (double_demo exists to fail it).
FLOAT_ELFS := $(BUILD)/pi_demo.elf $(BUILD)/cycles_test.elf $(BUILD)/file_echo.elf

.SECONDARY:
.PHONY: all host run-% report resources check-double clean help
all: $(ELFS) $(BUILD)/host/pi_demo

help:
	@echo "make                 build all firmware (build/*.elf) and the host demo"
	@echo "make run-NAME        run build/NAME.elf in QEMU; exit status = firmware verdict"
	@echo "                     (ARGS='...' passes a command line to the firmware)"
	@echo "make report          the target table: every board and precision, instructions,"
	@echo "                     estimated cycles, flash, stack, replay error (target_table.py)"
	@echo "make resources       flash/RAM, stack (static + painted), double-free check"
	@echo "make TARGET=m7 PRECISION=double pil   the PIL firmware for another board (board/)"
	@echo "make check-double    check_no_double.sh on the float firmware"

$(BUILD)/%.o: %.c board/$(TARGET)/board.mk | $(BUILD)/demo
	$(CC) $(CFLAGS) -c $< -o $@

$(BUILD)/demo/double_demo.o: CFLAGS := $(filter-out -Werror=double-promotion -Wdouble-promotion,$(CFLAGS))

$(BUILD)/%.elf: $(BUILD)/demo/%.o $(CORE_OBJ) mcu.ld board/$(TARGET)/memory.ld $(BUILD)/board.env
	$(CC) $(LDFLAGS) -Wl,-Map=$(BUILD)/$*.map -o $@ $(filter %.o,$^) $(LDLIBS)

$(BUILD)/demo:
	mkdir -p $@ $(BUILD)/host

# run.sh reads the QEMU machine of an ELF from the board.env beside it.
$(BUILD)/board.env: board/$(TARGET)/board.mk | $(BUILD)/demo
	printf 'QEMU_MACHINE=%s\nQEMU_CPU=%s\n' '$(QEMU_MACHINE)' '$(QEMU_CPU)' > $@

$(BUILD)/host/pi_demo: demo/pi_demo.c hal_host.c hostio_stdio.c print.c hal.h | $(BUILD)/demo
	$(HOSTCC) $(HOSTCFLAGS) -o $@ $(filter %.c,$^) -lm

host: $(BUILD)/host/pi_demo

# run.sh carries the QEMU flags (timeout, icount, semihosting) for the tests too.
run-%: $(BUILD)/%.elf
	ICOUNT_SHIFT=$(ICOUNT_SHIFT) QEMU_TIMEOUT=$(QEMU_TIMEOUT) ./run.sh $< $(ARGS)


check-double: $(FLOAT_ELFS)
	@for f in $^; do NM=$(NM) ./check_no_double.sh $$f || exit 1; done

# The project's venv when there is one (the table imports wmr_asmc).
PYTHON ?= $(if $(wildcard ../.venv/bin/python),../.venv/bin/python,python3)
report:
	@$(PYTHON) -m wmr_asmc.mcu.target_table

resources: $(FLOAT_ELFS)
	@BUILD=$(BUILD) ICOUNT_SHIFT=$(ICOUNT_SHIFT) ./report.sh $(FLOAT_ELFS)

clean:
	rm -rf $(BUILD)

-include $(wildcard $(BUILD)/*.d $(BUILD)/*/*.d)

# ---- The generated controller --------------------------------------------
# GEN_DIR holds the generated float C (wmr_*.c/.h).
GEN_DIR ?= ../generated/$(PRECISION)
# The typed float ASMC API (the two files its header asks for), and the raw
# step, which the bench times beside it.
GEN_ASMC_OBJ := $(BUILD)/gen/wmr_asmc_controller.o $(BUILD)/gen/wmr_controller.o \
                $(BUILD)/gen/wmr_asmc_step.o $(BUILD)/bench/step_typed.o
BENCH_OBJ := $(BUILD)/bench/step_bench.o $(BUILD)/bench/step_handwritten.o \
             $(BUILD)/bench/handwritten/asmc_step.o $(BUILD)/bench/step_raw_casadi.o \
             $(BUILD)/bench/step_handwritten_guarded.o $(BUILD)/bench/handwritten/asmc_guarded.o \
             $(BUILD)/pil/replay_reader.o $(GEN_ASMC_OBJ)

$(BUILD)/bench/%.o $(BUILD)/pil/%.o: CFLAGS += -Ipil -Ibench -I$(GEN_DIR) -I$(GEN_DIR)/..
$(BUILD)/bench/%.o: bench/%.c board/$(TARGET)/board.mk
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@
$(BUILD)/pil/%.o: pil/%.c board/$(TARGET)/board.mk
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@
# Generated code: same flags, its own warnings are the generator's business
# but double promotion stays an error; without -fsingle-precision-constant,
# so a double literal the float build let through would show in the no-double
# check instead of being silently narrowed.
$(BUILD)/gen/%.o: $(GEN_DIR)/%.c board/$(TARGET)/board.mk
	@mkdir -p $(dir $@)
	$(CC) $(filter-out -fsingle-precision-constant,$(CFLAGS)) -I$(GEN_DIR) -c $< -o $@

$(BUILD)/step_bench.elf: $(BENCH_OBJ) $(CORE_OBJ) mcu.ld board/$(TARGET)/memory.ld $(BUILD)/board.env
	$(CC) $(LDFLAGS) -Wl,-Map=$(BUILD)/step_bench.map -o $@ $(filter %.o,$^) $(LDLIBS)

PIL_OBJ := $(BUILD)/pil/replay_main.o $(BUILD)/pil/replay_reader.o \
           $(BUILD)/bench/step_handwritten.o $(BUILD)/bench/handwritten/asmc_step.o \
           $(BUILD)/bench/step_raw_casadi.o \
           $(BUILD)/bench/step_handwritten_guarded.o $(BUILD)/bench/handwritten/asmc_guarded.o \
           $(GEN_ASMC_OBJ)
$(BUILD)/pil_replay.elf: $(PIL_OBJ) $(CORE_OBJ) mcu.ld board/$(TARGET)/memory.ld $(BUILD)/board.env
	$(CC) $(LDFLAGS) -Wl,-Map=$(BUILD)/pil_replay.map -o $@ $(filter %.o,$^) $(LDLIBS)

$(BUILD)/pil/%.o: CFLAGS += -I.
# The closed loop is the generated period of the kind its config picks from
# the kinds table, so it links what wmr_kinds.h asks for: every generated
# source (--gc-sections drops what no row reaches); the metrics are generated too.
CLOSED_GEN := $(basename $(notdir $(wildcard $(GEN_DIR)/wmr_*.c)))
CLOSED_OBJ := $(BUILD)/pil/closed_loop_main.o $(BUILD)/pil/plant_world.o \
              $(CLOSED_GEN:%=$(BUILD)/gen/%.o)
$(BUILD)/pil_closed_loop.elf: $(CLOSED_OBJ) $(CORE_OBJ) mcu.ld board/$(TARGET)/memory.ld $(BUILD)/board.env
	$(CC) $(LDFLAGS) -Wl,-Map=$(BUILD)/pil_closed_loop.map -o $@ $(filter %.o,$^) $(LDLIBS)

PIL_ELFS := $(BUILD)/pil_replay.elf $(BUILD)/step_bench.elf $(BUILD)/pil_closed_loop.elf
.PHONY: pil check-double-pil
pil: $(PIL_ELFS)
# The firmware that runs the generated float controller links no double code.
check-double-pil: $(PIL_ELFS)
	@for elf in $^; do NM=$(NM) ./check_no_double.sh $$elf || exit 1; done

# The same closed loop and generated float C on x86 (hal_host.c).
HOST_CLOSED_SRC := pil/closed_loop_main.c pil/plant_world.c hal_host.c \
                   hostio_stdio.c print.c $(CLOSED_GEN:%=$(GEN_DIR)/%.c)
$(BUILD)/host/pil_closed_loop: $(HOST_CLOSED_SRC) | $(BUILD)/demo
	$(HOSTCC) $(HOSTCFLAGS) -I$(GEN_DIR) -I$(GEN_DIR)/.. -Ipil -o $@ $(HOST_CLOSED_SRC) -lm
