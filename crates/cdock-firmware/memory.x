/* QEMU mps2-an386 (Cortex-M4F) and mps2-an500 (Cortex-M7): code in the 4 MiB SSRAM at
   0x0000_0000 (read-only here, as flash would be), data and stack in the SRAM at
   0x2000_0000, of which only 256 KiB are declared (a microcontroller's worth: STM32F4
   192 KiB, i.MX RT1060 1 MiB). cortex-m-rt puts the stack at the top of RAM, growing down
   towards the statics; the stack region is [_stack_end, _stack_start). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 256K
}
