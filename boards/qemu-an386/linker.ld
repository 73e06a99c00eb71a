/* SPDX-License-Identifier: MIT */
/* mps2-an386 (Cortex-M4F) under qemu-system-arm: 4 MiB code RAM at 0, 4 MiB data RAM at
   0x20000000 (the AN386 memory map QEMU models). -kernel loads this ELF's segments where they say. */
MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  DATA (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(headkit_reset)
__stack_top = ORIGIN(DATA) + LENGTH(DATA);

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > CODE
  .text : { *(.text*) *(.rodata*) . = ALIGN(4); } > CODE
  .ARM.exidx : { *(.ARM.exidx*) } > CODE
  .init_array : {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > CODE
  /* Where the head is at power-up, and whether --flash was given, written by
     tools/qemu-head.sh through QEMU's -device loader before the image runs: never loaded,
     never zeroed. */
  .power_up (NOLOAD) : { KEEP(*(.power_up)) . = ALIGN(16); } > DATA
  ASSERT(ADDR(.power_up) == 0x20000000, "tools/qemu-head.sh writes the power-up block at 0x20000000")
  .data : {
    __data_start = .;
    *(.data*)
    . = ALIGN(4);
    __data_end = .;
  } > DATA AT > CODE
  __data_load = LOADADDR(.data);
  .bss (NOLOAD) : {
    __bss_start = .;
    *(.bss*) *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > DATA
  __heap_start = .;
}
