#!/usr/bin/env bash
# meshes/ holds exactly what tools/make_meshes.cpp makes: regenerate and compare byte for byte.
# Usage: meshes_reproducible_test.sh /path/to/balloon_make_meshes /path/to/source
set -eu
tool="$1"; src="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
"$tool" "$tmp" >/dev/null
for f in heart_foil.obj bear.obj twisty_long.obj; do
  cmp "$tmp/$f" "$src/meshes/$f" || { echo "FAIL meshes/$f differs from what balloon_make_meshes makes"; exit 1; }
  echo "ok   meshes/$f"
done
