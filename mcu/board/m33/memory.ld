/* mps2-an505: the Secure alias of ZBT SSRAM1 at 0x10000000 holds code and the
 * vector table (the core's reset VTOR_S), the Secure alias of SSRAM2 at
 * 0x38000000 the data (QEMU hw/arm/mps2-tz.c). */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x10000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x38000000, LENGTH = 2M
}
