/* QEMU's mps2-an386 (Cortex-M4): the image (the "flash") in ZBT SSRAM1 at 0, data and stack in
   ZBT SSRAM 2&3 at 0x20000000. The board has 4 MB of each; the firmware is given the sizes of a
   mid-range Cortex-M4F/M7 part instead (1 MB of flash, 256 KB of RAM), so the link fails if the
   firmware outgrows one, and the painted stack the high-water mark is read from is 256 KB. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 1M
  RAM   : ORIGIN = 0x20000000, LENGTH = 256K
}
