/* STM32F405RG as QEMU's netduinoplus2 models it: 1 MiB flash at 0x08000000
   (aliased at 0, where the core fetches its vector table), 128 KiB SRAM.
   The last 128 KiB flash sector (sector 11) holds the parameter image. */
MEMORY
{
  FLASH  (rx)  : ORIGIN = 0x08000000, LENGTH = 896K
  PARAMS (r)   : ORIGIN = 0x080E0000, LENGTH = 128K
  RAM    (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
ENTRY(Reset_Handler)
_estack = ORIGIN(RAM) + LENGTH(RAM);
__params_start = ORIGIN(PARAMS);
__params_size = LENGTH(PARAMS);
SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
  .text : { *(.text*) *(.rodata*) . = ALIGN(4); } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  .init_array : { __init_array_start = .; KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array)) __init_array_end = .; } > FLASH
  _sidata = LOADADDR(.data);
  .data : { _sdata = .; *(.data*) . = ALIGN(4); _edata = .; } > RAM AT > FLASH
  .bss (NOLOAD) : { _sbss = .; *(.bss*) *(COMMON) . = ALIGN(4); _ebss = .; } > RAM
  /* At least 8 KiB of stack between the end of .bss and the top of RAM. */
  ASSERT(_ebss + 8K <= _estack, "no room for the stack")
}
