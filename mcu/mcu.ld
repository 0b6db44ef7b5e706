/* QEMU mps2-an386 (Cortex-M4F): ZBT SSRAM1 at 0x00000000 plays the flash
 * (QEMU fetches the initial SP/PC from 0x0), ZBT SSRAM2&3 at 0x20000000 is
 * the data RAM. Both are 4 MiB in QEMU (hw/arm/mps2.c); a real part is far
 * smaller, which is why `make report` prints the sizes actually used. */

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* Deliberately modest so the report shows a budget a real MCU could meet;
 * painted at reset so firmware can report its high-water mark. */
STACK_SIZE = DEFINED(STACK_SIZE) ? STACK_SIZE : 16K;

ENTRY(Reset_Handler)

SECTIONS
{
    .text :
    {
        KEEP(*(.vectors))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    /* libgcc unwinding tables; kept small and out of RAM. */
    .ARM.exidx :
    {
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    } > FLASH

    .data : ALIGN(4)
    {
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end = .;
    } > RAM AT > FLASH
    __data_load = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(4)
    {
        __bss_start = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        __bss_end = .;
    } > RAM

    /* No heap section at all: anything that pulls in malloc fails to link
     * (no _sbrk is provided) and check_no_heap in the report catches the rest. */
    .stack (NOLOAD) : ALIGN(8)
    {
        __stack_bottom = .;
        . += STACK_SIZE;
        . = ALIGN(8);
        __stack_top = .;
    } > RAM

    /DISCARD/ : { *(.ARM.attributes.discard) }
}
