/* nRF51822 (QFAA, as on the BBC micro:bit): 256 KiB of flash at 0x0, 16 KiB of RAM. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   : ORIGIN = 0x20000000, LENGTH = 16K
}
