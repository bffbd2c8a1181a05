/* Memory map of the Arm MPS2+ AN386 (Cortex-M4 with FPU), as emulated by qemu-system-arm -M mps2-an386:
   4 MiB of code memory at 0x00000000 and 4 MiB of data memory at 0x20000000. The image is laid out as on a
   flash part: code and constants in FLASH, initialised data copied to RAM by Reset_Handler, .bss zeroed.
   There is no heap section: the firmware must not allocate (checked on the linked image). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(Reset_Handler)
__StackTop = ORIGIN(RAM) + LENGTH(RAM);
__StackSize = DEFINED(__StackSize) ? __StackSize : 16K; /* --defsym=__StackSize=... from CMake */

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH

  .text :
  {
    *(.text*)
    *(.rodata*)
    KEEP(*(.init))
    KEEP(*(.fini))
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH

  .preinit_array : { PROVIDE_HIDDEN(__preinit_array_start = .); KEEP(*(.preinit_array*)) PROVIDE_HIDDEN(__preinit_array_end = .); } > FLASH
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

  .data :
  {
    __data_start__ = .;
    *(.data*)
    . = ALIGN(4);
    __data_end__ = .;
  } > RAM AT > FLASH
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    __bss_start__ = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end__ = .;
  } > RAM

  /* newlib's semihosting stdio (self-test image only) places its heap after .bss. */
  end = .;
  _end = .;
  PROVIDE(__end__ = .);

  ASSERT(__bss_end__ + __StackSize <= __StackTop, "RAM overflow: .data + .bss + stack exceed the RAM region")
}
