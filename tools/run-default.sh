#!/usr/bin/env bash
# README command 1: install what is needed, build, and run the main job.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/tools/install-deps.sh"
bash "$root/tools/build.sh"
"${BALLOON_BUILD_DIR:-$root/build}/balloon" simulate --out "${BALLOON_OUT:-balloon-out}"
