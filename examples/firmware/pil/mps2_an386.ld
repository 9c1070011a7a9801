/* Linker script for QEMU's mps2-an386 board (ARM MPS2+ FPGA image AN386: Cortex-M4 with FPv4-SP FPU).
 * Memory map (QEMU hw/arm/mps2.c, AN386 = AN385 map): ZBT SSRAM1, 4 MiB at 0x00000000, holds the
 * vector table and the image (QEMU loads the ELF there and boots from the vector table at 0);
 * ZBT SSRAM2/3, 4 MiB at 0x20000000, is data RAM. The stack is placed at the top of RAM and sized
 * by __stack_size__. The image uses no heap.
 */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

__stack_size__ = 0x2000;   /* 8 KiB: the image measures its own use (docs/pil.md) */

SECTIONS
{
  .text :
  {
    KEEP(*(.isr_vector))
    *(.text*)
    KEEP(*(.init))
    KEEP(*(.fini))
    *(.rodata*)
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .preinit_array : { PROVIDE_HIDDEN(__preinit_array_start = .); KEEP(*(.preinit_array*)); PROVIDE_HIDDEN(__preinit_array_end = .); } > FLASH
  .init_array : { PROVIDE_HIDDEN(__init_array_start = .); KEEP(*(SORT(.init_array.*))); KEEP(*(.init_array*)); PROVIDE_HIDDEN(__init_array_end = .); } > FLASH
  .fini_array : { PROVIDE_HIDDEN(__fini_array_start = .); KEEP(*(SORT(.fini_array.*))); KEEP(*(.fini_array*)); PROVIDE_HIDDEN(__fini_array_end = .); } > FLASH

  . = ALIGN(4);
  __etext = .;

  .data : AT (__etext)
  {
    __data_start__ = .;
    *(.data*)
    . = ALIGN(4);
    __data_end__ = .;
  } > RAM

  .bss (NOLOAD) :
  {
    __bss_start__ = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end__ = .;
  } > RAM

  .heap (NOLOAD) :
  {
    . = ALIGN(8);
    __end__ = .;
    PROVIDE(end = .);
    PROVIDE(_end = .);
    __HeapBase = .;
  } > RAM

  __StackTop = ORIGIN(RAM) + LENGTH(RAM);
  __StackLimit = __StackTop - __stack_size__;
  __HeapLimit = __StackLimit;
  PROVIDE(__stack = __StackTop);
  ASSERT(__HeapBase <= __StackLimit, "RAM overflow: .data + .bss + stack do not fit")
}
