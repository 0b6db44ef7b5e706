/* mps2-an386: ZBT SSRAM1 at 0x00000000 plays the flash (QEMU fetches the
 * initial SP/PC from 0x0), ZBT SSRAM2&3 at 0x20000000 is the data RAM; both
 * 4 MiB in QEMU (hw/arm/mps2.c). A real part is far smaller, which is why
 * `make report` prints the sizes actually used. */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
