#!/usr/bin/env bash
# Compiles the face-board firmware core for a Cortex-M4 (thumbv7em, freestanding) with clang
# and prints its code size and the size of its state: proof that an STM32 project can build it
# as is. Not part of CI. Usage: tests/hardware/face_board/cross_compile.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
# A freestanding target has no <string.h>; the firmware needs only these three.
mkdir -p "$out/include"
cat > "$out/include/string.h" <<'H'
#include <stddef.h>
void* memcpy(void*, const void*, size_t);
void* memmove(void*, const void*, size_t);
void* memset(void*, int, size_t);
H
flags=(--target=thumbv7em-none-eabi -mcpu=cortex-m4 -mthumb -ffreestanding -std=c11 -Os
       -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Werror
       -I"$root" -isystem "$out/include")
for f in face_protocol face_firmware; do
  clang "${flags[@]}" -c "$root/hardware/face_board/firmware/$f.c" -o "$out/$f.o"
done
printf '#include "hardware/face_board/firmware/face_firmware.h"\nconst unsigned face_firmware_size = sizeof(face_firmware);\n' > "$out/size.c"
clang "${flags[@]}" -S -o - "$out/size.c" | grep -A1 'face_firmware_size:' | tail -1 |
  awk '{print "sizeof(face_firmware) on Cortex-M4:", $2, "bytes"}'
size "$out"/face_protocol.o "$out"/face_firmware.o
