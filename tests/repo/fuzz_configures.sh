#!/usr/bin/env bash
# The fuzz preset configures: its targets' source lists name files that exist. The fuzz targets
# build and run only in ./test.sh's second part and only with clang, so the default suite checks
# the configure step, which is where a moved source file shows first.
# Usage: fuzz_configures.sh SOURCE_DIR WORK_DIR (exit 77, skipped, without clang++).
set -euo pipefail
src=$1 work=$2
command -v clang++ > /dev/null || { echo "clang++ not found: the fuzz preset cannot be configured here"; exit 77; }
rm -rf "$work" && mkdir -p "$work"
cd "$src"
if ! cmake --preset fuzz -B "$work/build" > "$work/configure.log" 2>&1; then
  cat "$work/configure.log"
  echo "FAIL: cmake --preset fuzz does not configure"
  exit 1
fi
echo "ok: cmake --preset fuzz configures"
