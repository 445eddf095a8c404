/* Memory map of QEMU's mps2-an500 (Arm MPS2 with the AN500 image, Cortex-M7): code in the
   4 MiB ZBT SSRAM1 at 0, data and the stack in the 4 MiB SSRAM2/3 at 0x20000000. There is no
   heap: _sbrk in startup.cpp refuses every request. */
MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
STACK_SIZE = 64K;
ENTRY(geoflight_reset_handler)

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > CODE
  .text : {
    *(.text*)
    KEEP(*(.init)) KEEP(*(.fini))
    *(.rodata*)
    . = ALIGN(4);
  } > CODE
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > CODE
  .init_array : {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array))
    __init_array_end = .;
  } > CODE
  __data_load = .;
  .data : AT(__data_load) {
    __data_start = .;
    *(.data*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM
  .bss (NOLOAD) : {
    __bss_start = .;
    *(.bss*) *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM
  .stack (NOLOAD) : {
    . = ALIGN(8);
    . += STACK_SIZE;
    __stack_top = .;
  } > RAM
}
