#!/usr/bin/env bash
# Configures and builds balloon (Release, Ninja, ccache when present) into ./build.
# Usage: tools/build.sh [extra cmake -D options]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BALLOON_BUILD_DIR:-$root/build}"
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"  # outside the checkout
export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1      # hits across clones in other folders
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build" --parallel "$(nproc)"
