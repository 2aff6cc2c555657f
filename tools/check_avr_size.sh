#!/bin/sh
# check_avr_size.sh AVR_SIZE ELF FLASH_MAX RAM_MAX: prints avr-size's figures
# and fails when flash (text + data) or static RAM (data + bss) is over budget.
set -eu
size=$1 elf=$2 flash_max=$3 ram_max=$4
"$size" --format=avr --mcu=atmega328p "$elf" || "$size" "$elf"
set -- $("$size" "$elf" | tail -n 1)
text=$1 data=$2 bss=$3
flash=$((text + data)) ram=$((data + bss))
echo "firmware: flash $flash of $flash_max bytes, static RAM $ram of $ram_max bytes"
if [ "$flash" -gt "$flash_max" ] || [ "$ram" -gt "$ram_max" ]; then
  echo "firmware: over budget" >&2
  exit 1
fi
