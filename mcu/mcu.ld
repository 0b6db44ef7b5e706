/* One linker script for every board: the board's memory map comes from
 * board/<target>/memory.ld (found through -L board/<target>). */
INCLUDE memory.ld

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
