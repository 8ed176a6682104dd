#!/usr/bin/env bash
# Builds and runs the libFuzzer target of the face-board parser for SECONDS (default 30).
# Needs clang; not part of the CMake build or CI. Usage: tests/hardware/face_board/fuzz/run.sh [SECONDS]
set -euo pipefail
root="$(cd "$(dirname "$0")/../../../.." && pwd)"
out="${TMPDIR:-/tmp}/face_parser_fuzzer"
mkdir -p "$out/corpus"
clang -std=c11 -O1 -g -fsanitize=fuzzer,address,undefined -I"$root" \
  "$root/tests/hardware/face_board/fuzz/face_parser_fuzzer.c" \
  "$root/hardware/face_board/firmware/face_protocol.c" \
  "$root/hardware/face_board/firmware/face_firmware.c" -o "$out/face_parser_fuzzer"
"$out/face_parser_fuzzer" -max_total_time="${1:-30}" -max_len=4096 "$out/corpus"
