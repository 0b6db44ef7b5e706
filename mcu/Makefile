# Bare-metal Cortex-M4F firmware for QEMU mps2-an386, plus an x86 build of
# the same application code. `make help` lists the targets.

BUILD        ?= build
ICOUNT_SHIFT ?= 0
QEMU_TIMEOUT ?= 60

CC      := arm-none-eabi-gcc
SIZE    := arm-none-eabi-size
NM      := arm-none-eabi-nm
HOSTCC  ?= gcc

ARCH    := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
WARN    := -Wall -Wextra -Wdouble-promotion -Werror=double-promotion
CFLAGS  := $(ARCH) -O2 -g -std=c11 -ffunction-sections -fdata-sections \
           -fstack-usage -fcallgraph-info=su -fsingle-precision-constant \
           $(WARN) -DMCU_TARGET -DMCU_ICOUNT_SHIFT=$(ICOUNT_SHIFT) -I.
# nano newlib for memcpy/strlen and float libm only; no crt0 (startup.c is
# ours), no nosys/rdimon (semihosting.c is ours), and no _sbrk anywhere so a
# stray malloc fails at link time.
LDFLAGS := $(ARCH) -T mcu.ld -nostartfiles --specs=nano.specs -Wl,--gc-sections
LDLIBS  := -lm

HOSTCFLAGS := -O2 -g -std=c11 -Wall -Wextra -Wdouble-promotion \
              -fsingle-precision-constant -I.

# `timeout` so a wedged firmware can never hang a test or CI job.
QEMU := timeout --kill-after=5 $(QEMU_TIMEOUT) qemu-system-arm -M mps2-an386 -cpu cortex-m4 \
        -nographic -monitor none -serial none \
        -icount shift=$(ICOUNT_SHIFT),sleep=off -chardev stdio,id=shc,mux=off
# Semihosting console on stdout (QEMU's default is stderr); icount with
# sleep=off makes virtual time a pure function of the instructions retired,
# so every run, including instruction counts, is bit-for-bit repeatable.
SEMI = -semihosting-config enable=on,target=native,chardev=shc,arg=$(1)$(foreach a,$(ARGS),$(comma)arg=$(a))

CORE_SRC := startup.c semihosting.c hostio_semihost.c print.c stack.c \
            hal_qemu.c cycles.c
CORE_OBJ := $(CORE_SRC:%.c=$(BUILD)/%.o)
APPS     := pi_demo cycles_test double_demo
ELFS     := $(APPS:%=$(BUILD)/%.elf)
# Firmware that must pass check_no_double.sh (double_demo exists to fail it).
FLOAT_ELFS := $(BUILD)/pi_demo.elf $(BUILD)/cycles_test.elf

.SECONDARY:
.PHONY: all host run-% report check-double clean help
all: $(ELFS) $(BUILD)/host/pi_demo

help:
	@echo "make                 build all firmware (build/*.elf) and the host demo"
	@echo "make run-NAME        run build/NAME.elf in QEMU; exit status = firmware verdict"
	@echo "                     (ARGS='...' passes a command line to the firmware)"
	@echo "make report          flash/RAM, stack (static + painted), double-free check"
	@echo "make check-double    check_no_double.sh on the float firmware"

$(BUILD)/%.o: %.c | $(BUILD)/demo
	$(CC) $(CFLAGS) -c $< -o $@

$(BUILD)/demo/double_demo.o: CFLAGS := $(filter-out -Werror=double-promotion -Wdouble-promotion,$(CFLAGS))

$(BUILD)/%.elf: $(BUILD)/demo/%.o $(CORE_OBJ) mcu.ld
	$(CC) $(LDFLAGS) -Wl,-Map=$(BUILD)/$*.map -o $@ $(filter %.o,$^) $(LDLIBS)

$(BUILD)/demo:
	mkdir -p $@ $(BUILD)/host

$(BUILD)/host/pi_demo: demo/pi_demo.c hal_host.c hostio_stdio.c print.c stack_host.c hal.h | $(BUILD)/demo
	$(HOSTCC) $(HOSTCFLAGS) -o $@ $(filter %.c,$^) -lm

host: $(BUILD)/host/pi_demo

run-%: $(BUILD)/%.elf
	$(QEMU) $(call SEMI,$*) -kernel $<

comma := ,

check-double: $(FLOAT_ELFS)
	@for f in $^; do NM=$(NM) ./check_no_double.sh $$f || exit 1; done

report: $(FLOAT_ELFS)
	@BUILD=$(BUILD) QEMU_RUN="$(QEMU)" ./report.sh $(FLOAT_ELFS)

clean:
	rm -rf $(BUILD)
