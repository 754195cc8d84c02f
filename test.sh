#!/usr/bin/env bash
# Installs what is missing, builds (incrementally) and runs the whole test suite with ctest.
#   ./test.sh              default preset (RelWithDebInfo)
#   ./test.sh asan         AddressSanitizer + UndefinedBehaviorSanitizer build of the same tests
set -euo pipefail
cd "$(dirname "$0")"
preset="${1:-default}"

./scripts/install-deps.sh
# Reproducible software rendering for the golden-image tests (see docs/rendering.md).
export LP_NUM_THREADS="${LP_NUM_THREADS:-1}"

cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset"
ctest --preset "$preset"
