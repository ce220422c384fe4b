#!/usr/bin/env bash
# Builds the ATmega2560 firmware (firmware/microsteer_mega, docs/firmware.md) with Debian's
# avr-g++ and avr-libc (gcc-avr, avr-libc, binutils-avr in scripts/deps.sh): the sketch's own
# files and the portable amplifier logic it shares with the emulator (src/amplifier/portable),
# linked into an .elf and an Intel .hex for avrdude. Prints flash and RAM use and fails if the
# firmware does not compile (warnings are errors) or does not fit the chip.
#   scripts/build-firmware.sh [OUT_DIR]     (default: build/firmware)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
out=${1:-build/firmware}
mkdir -p "$out/obj"

for tool in avr-g++ avr-objcopy avr-size; do
  command -v "$tool" > /dev/null || { echo "build-firmware: $tool missing (scripts/deps.sh)" >&2; exit 2; }
done

# The Mega's stk500v2 bootloader keeps the top 8 KiB of the 256 KiB flash; 8 KiB of SRAM.
flash_max=$((256 * 1024 - 8 * 1024))
ram_max=$((8 * 1024))

sources=(firmware/microsteer_mega/*.cpp src/amplifier/portable/*.cpp)
flags=(-mmcu=atmega2560 -DF_CPU=16000000UL -Os -std=c++14
  -fno-exceptions -fno-rtti -fno-threadsafe-statics -ffunction-sections -fdata-sections
  -fstack-usage -Wall -Wextra -Wpedantic -Werror
  -Iinclude/amplifier -Ifirmware/microsteer_mega)

objects=()
for src in "${sources[@]}"; do
  obj="$out/obj/$(echo "$src" | tr '/' '_').o"
  avr-g++ "${flags[@]}" -c "$src" -o "$obj"
  objects+=("$obj")
done
elf="$out/microsteer_mega.elf"
hex="$out/microsteer_mega.hex"
avr-g++ -mmcu=atmega2560 -Os -Wl,--gc-sections "${objects[@]}" -o "$elf"
avr-objcopy -O ihex -R .eeprom "$elf" "$hex"

section() { avr-size -A "$elf" | awk -v s="$1" '$1 == s { print $2; found = 1 } END { if (!found) print 0 }'; }
text=$(section .text)
data=$(section .data)
bss=$(section .bss)
noinit=$(section .noinit)
flash=$((text + data))
ram=$((data + bss + noinit))
# The deepest stack frame (-fstack-usage), for the RAM left to the stack.
deepest=$(cat "$out"/obj/*.su | sort -t$'\t' -k2 -n | tail -1 | cut -f1,2 | tr '\t' ' ')

echo "firmware: $hex"
echo "firmware: flash $flash bytes of $flash_max ($((100 * flash / flash_max)) %; .text $text + .data $data)"
echo "firmware: RAM $ram bytes of $ram_max static ($((100 * ram / ram_max)) %; .data $data + .bss $bss + .noinit $noinit), the rest is stack"
echo "firmware: largest stack frame: $deepest bytes"
if ((flash > flash_max)); then
  echo "build-firmware: $flash bytes of flash do not fit the $flash_max the bootloader leaves" >&2
  exit 1
fi
if ((ram > ram_max)); then
  echo "build-firmware: $ram bytes of RAM do not fit the ATmega2560's $ram_max" >&2
  exit 1
fi
