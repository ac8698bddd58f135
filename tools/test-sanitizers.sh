#!/usr/bin/env bash
# The whole test suite built with AddressSanitizer + UndefinedBehaviorSanitizer (gcc), in
# ./build-asan. Any report fails the run (halt_on_error, no recovery for UB).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BALLOON_ASAN_DIR:-$root/build-asan}"
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="-O1 -g" -DBALLOON_SANITIZE=ON -DBALLOON_BUILD_PYTHON=OFF >/dev/null
cmake --build "$build" --parallel "$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=1:suppressions=$root/tools/asan.supp"
export LSAN_OPTIONS="suppressions=$root/tools/lsan.supp"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$root/tools/ubsan.supp"
cd "$build"
# ASan keeps freed memory in quarantine (256 MB), so resident memory grows by design here: the
# "memory stays bounded" test is meaningful only in the normal build, where it runs.
# The two "meets it against a fine reference" tests are minutes-long physics runs in this -O1
# debug build (Eigen's assertions on); the normal build runs them, and "A tighter tolerance
# chooses ..." takes the model-selection code through the sanitizers here.
echo "test-sanitizers: excluding 'Memory stays bounded' (ASan's quarantine grows the resident set by design)"
echo "test-sanitizers: excluding 'The model chosen for a tolerance meets it' (long runs; the normal build runs them)"
# The installed-package consumers (install.*) build other projects, with their own flags, against
# the instrumented libraries, and the Python module would need the sanitizer runtime preloaded into
# /usr/bin/python3: the normal build runs both. The C interface is sanitized here (c.api).
echo "test-sanitizers: excluding install.* (consumer projects) and not building the Python module"
# The bouquet and the box scenes (200 and 300 steps of 7 and 6 bodies) take minutes here (the
# bouquet 4 min); the normal build runs them, and the box's control run (100 steps, the box
# contact), the crumpling envelope (self contact) and the physics contact tests take the contact
# code through the sanitizers here.
echo "test-sanitizers: excluding the bouquet and box scenes' full runs (minutes here; the normal build runs them)"
ctest --output-on-failure --parallel "$(nproc)" --timeout 1800 \
  -E "Memory stays bounded|The model chosen for a tolerance meets it|^install\\.|The bouquet in a gusting wind|Balloons poured into a box never intersect"
