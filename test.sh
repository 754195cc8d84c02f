#!/usr/bin/env bash
# Installs what is missing, builds (incrementally) and runs the whole test suite with ctest.
#   ./test.sh              default preset (RelWithDebInfo)
#   ./test.sh asan         AddressSanitizer + UndefinedBehaviorSanitizer build of the same tests
# After the default suite, the readers' fuzz targets run a fixed number of inputs each
# (build/fuzz, clang; docs/reliability.md). ERSA_SKIP_FUZZ=1 leaves them out.
set -euo pipefail
cd "$(dirname "$0")"
preset="${1:-default}"

./scripts/install-deps.sh
# Reproducible software rendering for the golden-image tests (see docs/rendering.md).
export LP_NUM_THREADS="${LP_NUM_THREADS:-1}"

cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset"
ctest --preset "$preset"

if [ "$preset" = default ] && [ -z "${ERSA_SKIP_FUZZ:-}" ]; then
  if command -v clang++ > /dev/null 2>&1; then
    cmake --preset fuzz > /dev/null
    cmake --build --preset fuzz
    ctest --preset fuzz
  else
    echo "test.sh: clang++ not found: the fuzz targets (ctest -L fuzz) were not run" >&2
  fi
fi
