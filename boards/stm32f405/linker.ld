/* SPDX-License-Identifier: MIT */
/* STM32F405RG: 1 MiB flash at 0x08000000, 128 KiB SRAM at 0x20000000 (the 64 KiB CCM at
   0x10000000 is left unused). The head's budget is far smaller (64 KiB / 16 KiB): the
   build prints the use and fails beyond it (size_check.sh). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

ENTRY(headkit_reset)
__stack_size = 4K;

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > FLASH
  .text : { *(.text*) *(.rodata*) . = ALIGN(4); } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  .init_array : {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH
  .data : {
    __data_start = .;
    *(.data*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);
  .bss (NOLOAD) : {
    __bss_start = .;
    *(.bss*) *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM
  /* The stack sits right after .bss, so the RAM the image uses is one figure. */
  .stack (NOLOAD) : {
    . = ALIGN(8);
    . = . + __stack_size;
    __stack_top = .;
  } > RAM
}
