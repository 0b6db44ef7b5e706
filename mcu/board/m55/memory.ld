/* mps3-an547: ITCM at 0x00000000 (512 KiB, the reset VTOR_S is 0) holds code
 * and vectors, DTCM at 0x20000000 (512 KiB) the data (QEMU hw/arm/mps2-tz.c). */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 512K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 512K
}
