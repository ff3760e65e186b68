/* Hion — output sections shared by the Cortex-M linker scripts (INCLUDEd after MEMORY, which
 * defines FLASH and RAM).
 *
 * RAM layout, from ORIGIN(RAM) upwards:
 *   .data        initialised data (its initial values are stored in FLASH after .text)
 *   .bss         zero-initialised data
 *   .heap        __heap_size bytes (default 16 KiB) for newlib's malloc through _sbrk:
 *                [end, __heap_end__)
 *   .stack       a 256-byte guard region (the startup code makes it inaccessible with the MPU,
 *                so a stack overflow is a MemManage fault, not silent corruption), then
 *                __stack_size bytes (default 32 KiB) of main stack, [__stack_limit__,
 *                __stack_top__). The startup code paints it so hion_stack_used() can report the
 *                high-water mark.
 * Both sizes can be changed at link time: -Wl,--defsym=__stack_size=8192 (hion_add_firmware's
 * STACK_SIZE / HEAP_SIZE options). Everything is 8-byte aligned (AAPCS stack alignment).
 * `arm-none-eabi-size` (Berkeley format) counts .heap and .stack in "bss": RAM = data + bss.
 */
ENTRY(Reset_Handler)

__stack_size = DEFINED(__stack_size) ? __stack_size : 0x8000;
__heap_size  = DEFINED(__heap_size)  ? __heap_size  : 0x4000;
__stack_guard_size = 256;

SECTIONS
{
  .text :
  {
    KEEP(*(.isr_vector))
    *(.text .text.* .gnu.linkonce.t.*)
    *(.glue_7) *(.glue_7t) *(.vfp11_veneer) *(.v4_bx)
    *(.rodata .rodata.* .gnu.linkonce.r.*)
    KEEP(*(.init))
    KEEP(*(.fini))
    . = ALIGN(8);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .preinit_array :
  {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array*))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > FLASH
  .init_array :
  {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array*))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > FLASH
  .fini_array :
  {
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array*))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } > FLASH

  .data : ALIGN(8)
  {
    __data_start__ = .;
    *(.data .data.* .gnu.linkonce.d.*)
    . = ALIGN(8);
    __data_end__ = .;
  } > RAM AT > FLASH
  __data_load__ = LOADADDR(.data);
  __flash_end__ = LOADADDR(.data) + SIZEOF(.data);

  .bss (NOLOAD) : ALIGN(8)
  {
    __bss_start__ = .;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > RAM

  .heap (NOLOAD) : ALIGN(8)
  {
    end = .;
    __end__ = .;
    __heap_start__ = .;
    . += __heap_size;
    . = ALIGN(8);
    __heap_end__ = .;
  } > RAM

  .stack (NOLOAD) : ALIGN(256)
  {
    __stack_guard__ = .;
    . += __stack_guard_size;
    __stack_limit__ = .;
    . += __stack_size;
    . = ALIGN(8);
    __stack_top__ = .;
  } > RAM

  ASSERT(__stack_top__ <= ORIGIN(RAM) + LENGTH(RAM), "RAM overflow: data + bss + heap + stack")
  ASSERT(__flash_end__ <= ORIGIN(FLASH) + LENGTH(FLASH), "FLASH overflow")

  /* Debug sections stay where the default script puts them (not allocated). */
  .ARM.attributes 0 : { KEEP(*(.ARM.attributes)) }
}
