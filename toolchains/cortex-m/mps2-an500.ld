/* Hion — linker script for QEMU's mps2-an500 (Arm MPS2 board, AN500 FPGA image, Cortex-M7).
 *
 * Memory map (QEMU 7.2, hw/arm/mps2.c; checked with `info mtree` on this machine):
 *   0x00000000-0x003fffff  ZBT SSRAM1, 4 MiB  code: QEMU's -kernel loads the ELF here, the vector
 *                          table is read at 0x0 (VTOR resets to 0); used as "flash" below
 *   0x00400000-0x007fffff  mirror of SSRAM1
 *   0x20000000-0x203fffff  ZBT SSRAM2&3, 4 MiB: data, bss, heap, stack
 *   0x20400000-0x207fffff  mirror of SSRAM2&3
 *   0x60000000-0x60ffffff  PSRAM, 16 MiB, unused (AN386 has it at 0x21000000 instead)
 *   no block RAM at 0x01000000 (unlike AN386)
 *   0x40000000, 0x40001000 CMSDK APB timers 0/1 (25 MHz), 0x40002000 dual timer,
 *   0x40004000...          CMSDK UARTs (unused: output goes through semihosting)
 *   0xe000e010             SysTick (processor clock 25 MHz)
 * QEMU does not model the M7's caches or TCMs. On QEMU "flash" is RAM: a write to .text does not
 * fault.
 */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

INCLUDE hion-cortex-m-sections.ld
