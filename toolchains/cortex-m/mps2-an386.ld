/* Hion — linker script for QEMU's mps2-an386 (Arm MPS2 board, AN386 FPGA image, Cortex-M4F).
 *
 * Memory map (QEMU 7.2, hw/arm/mps2.c; checked with `info mtree` on this machine):
 *   0x00000000-0x003fffff  ZBT SSRAM1, 4 MiB  code: QEMU's -kernel loads the ELF here, the vector
 *                          table is read at 0x0 (VTOR resets to 0); used as "flash" below
 *   0x00400000-0x007fffff  mirror of SSRAM1
 *   0x01000000-0x01003fff  block RAM, 16 KiB (mirrored three times up to 0x0100ffff), unused
 *   0x20000000-0x203fffff  ZBT SSRAM2&3, 4 MiB: data, bss, heap, stack
 *   0x20400000-0x207fffff  mirror of SSRAM2&3
 *   0x21000000-0x21ffffff  PSRAM, 16 MiB, unused
 *   0x40000000, 0x40001000 CMSDK APB timers 0/1 (25 MHz), 0x40002000 dual timer,
 *   0x40004000...          CMSDK UARTs (unused: output goes through semihosting)
 *   0xe000e010             SysTick (processor clock 25 MHz)
 * On QEMU "flash" is RAM: a write to .text does not fault.
 */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

INCLUDE hion-cortex-m-sections.ld
