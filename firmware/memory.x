/* QEMU's mps2-an386 (Cortex-M4): ZBT SSRAM1 at 0 holds the image (the "flash"), ZBT SSRAM 2&3
   the data and the stack. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
