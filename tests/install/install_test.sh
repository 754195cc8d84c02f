#!/usr/bin/env bash
# install.package: the engine installs under a prefix and is usable from there alone.
set -euo pipefail
build="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
prefix="$tmp/prefix"
cmake --install "$build" --prefix "$prefix" > "$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }
# Nothing may land outside the prefix (an absolute DESTINATION does; seen when GNUInstallDirs'
# variables were still empty on a first configure).
outside=$(grep -E '^-- (Installing|Up-to-date): ' "$tmp/install.log" | grep -v -F -- "$prefix/" || true)
[ -z "$outside" ] || fail "installed outside the prefix: $outside"
for f in bin/ersa lib/libersa_core.a include/ersa/interpreter.hpp include/world/world.hpp \
         lib/cmake/ersa/ersaConfig.cmake lib/cmake/ersa/ersaCoreTargets.cmake lib/cmake/ersa/ersaSimTargets.cmake \
         share/ersa/scenarios/dip_or_place.yaml share/ersa/assets share/ersa/docs/schemas/result.schema.json share/ersa/report \
         lib/python3/dist-packages/ersa/__init__.py; do
  [ -e "$prefix/$f" ] || fail "$f not installed"
done
echo "ok: installed under a prefix"

# 1. An out-of-tree project on ersa::core only (the seam for a lab's own robot driver).
cmake -S "$src/examples/real_robot" -B "$tmp/rr" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > "$tmp/rr.log" 2>&1 \
  || { cat "$tmp/rr.log"; fail "configure examples/real_robot against the package"; }
cmake --build "$tmp/rr" > "$tmp/rr_build.log" 2>&1 || { cat "$tmp/rr_build.log"; fail "build examples/real_robot"; }
"$tmp/rr/real_robot" "$prefix/share/ersa/scenarios/programs/dip_or_place.json" dip place dip > "$tmp/rr.out" \
  || { cat "$tmp/rr.out"; fail "real_robot run"; }
grep -q "dip_in_container\|container" "$tmp/rr.out" || { cat "$tmp/rr.out"; fail "the dip case did not run"; }
grep -q "place" "$tmp/rr.out" || { cat "$tmp/rr.out"; fail "the place case did not run"; }
grep -q "^end: idle" "$tmp/rr.out" || { cat "$tmp/rr.out"; fail "the run did not end idle after the last object"; }
echo "ok: examples/real_robot built against find_package(ersa COMPONENTS core) and ran the shipped program ($(grep -c '^t=' "$tmp/rr.out") transitions)"

# 2. find_package(ersa) with the sim component resolves its dependencies.
mkdir -p "$tmp/simuser"
cat > "$tmp/simuser/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.25)
project(simuser LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(ersa REQUIRED COMPONENTS core sim)
add_executable(simuser main.cpp)
target_link_libraries(simuser PRIVATE ersa::sim)
CM
cat > "$tmp/simuser/main.cpp" <<'CPP'
#include <cstdio>
#include "task/scenario_yaml.hpp"
int main(int argc, char** argv) {
  auto s = task::load_scenario_file(argv[1]);
  if (!s) return std::fprintf(stderr, "%s\n", s.error().message.c_str()), 1;
  std::printf("scenario loaded: %zu object classes\n", s->object_classes.size());
  return 0;
}
CPP
cmake -S "$tmp/simuser" -B "$tmp/simuser/b" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" > "$tmp/su.log" 2>&1 \
  || { cat "$tmp/su.log"; fail "configure a project on ersa::sim"; }
cmake --build "$tmp/simuser/b" > "$tmp/su_build.log" 2>&1 || { cat "$tmp/su_build.log"; fail "build a project on ersa::sim"; }
"$tmp/simuser/b/simuser" "$prefix/share/ersa/scenarios/dip_or_place.yaml" || fail "ersa::sim user"
echo "ok: a project on ersa::sim loads the installed scenario"

# 3. The installed command, run from elsewhere, finds its data under the prefix.
cd "$tmp"
env -u ERSA_DATA_DIR "$prefix/bin/ersa" validate "$prefix/share/ersa/scenarios/programs/dip_or_place.json" > "$tmp/v.out" \
  || { cat "$tmp/v.out"; fail "installed ersa validate"; }
env -u ERSA_DATA_DIR "$prefix/bin/ersa" config "$prefix/share/ersa/scenarios/dip_or_place.yaml" > "$tmp/c.out" \
  || fail "installed ersa config"
env -u ERSA_DATA_DIR "$prefix/bin/ersa" snapshot "$prefix/share/ersa/scenarios/dip_or_place.yaml" --out "$tmp/snap.png" > "$tmp/s.out" 2>&1 \
  || { cat "$tmp/s.out"; fail "installed ersa snapshot"; }
[ -s "$tmp/snap.png" ] || fail "snapshot wrote no image"
echo "ok: the installed ersa validates, configures and renders with the installed data"

# 4. The installed Python package finds the installed data (the robot model for recognize).
ls "$prefix"/lib/python3/dist-packages/ersa/_ersa*.so > /dev/null || fail "the Python module is not installed"
# A sanitizer build's module needs the sanitizer runtime preloaded into the interpreter
# with its options (ERSA_TEST_PYTHON_PRELOAD and ERSA_TEST_PYTHON_ASAN_OPTIONS, set by
# tests/install/CMakeLists.txt; the preload is empty otherwise).
py_env=()
[ -z "${ERSA_TEST_PYTHON_PRELOAD:-}" ] || py_env=(LD_PRELOAD="$ERSA_TEST_PYTHON_PRELOAD" ASAN_OPTIONS="${ERSA_TEST_PYTHON_ASAN_OPTIONS:-}")
env -u ERSA_DATA_DIR "${py_env[@]}" PYTHONPATH="$prefix/lib/python3/dist-packages" /usr/bin/python3 -c "
import ersa, os
p = ersa.load_program('$prefix/share/ersa/scenarios/programs/dip_or_place.json')
assert not [d for d in p.validate() if d['severity'] == 'error']
assert os.environ['ERSA_DATA_DIR'] == os.path.realpath('$prefix/share/ersa') or os.environ['ERSA_DATA_DIR'] == '$prefix/share/ersa', os.environ['ERSA_DATA_DIR']
import numpy as np
assert ersa.recognize(np.arange(50) * 0.005, np.zeros((50, 7))) == []
" || fail "import ersa from the installed package"
echo "ok: import ersa from the install prefix, with its data"
