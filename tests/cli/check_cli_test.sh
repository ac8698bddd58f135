#!/usr/bin/env bash
# `balloon check` as a user runs it: exit codes, the report, the messages for bad input.
# Usage: check_cli_test.sh /path/to/balloon
set -u
balloon="$1"
src="${2:-}"
real="${BALLOON_REAL_MESHES:-$src/../shared/meshes/real}"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0
expect() {  # expect NAME WANT_STATUS PATTERN -- command...
  local name="$1" want="$2" pattern="$3"
  shift 4
  local out status
  out="$("$@" 2>&1)"
  status=$?
  if [ "$status" -ne "$want" ]; then
    echo "FAIL $name: exit $status, wanted $want"; echo "$out"; fail=1; return
  fi
  if ! grep -qE -- "$pattern" <<<"$out"; then
    echo "FAIL $name: output lacks /$pattern/"; echo "$out"; fail=1; return
  fi
  echo "ok   $name"
}
expect valid_icosphere 0 "verdict +valid envelope" -- "$balloon" check icosphere:3
expect json_report 0 '"valid": true' -- "$balloon" check icosphere:2 --json
expect json_counts 0 '"boundary_edges": 0' -- "$balloon" check icosphere:2 --json
expect level_out_of_range 2 "out of range: use 0\.\.6" -- "$balloon" check icosphere:9
expect bad_spec 2 "not a mesh spec" -- "$balloon" check icosphere:two
expect bad_radius 2 "radius" -- "$balloon" check icosphere:2 --radius -1
expect no_subcommand 2 "subcommand" -- "$balloon"
expect missing_file 2 "no such file" -- "$balloon" check "$tmp/nope.obj"
mkdir "$tmp/dir.obj"
expect directory 2 "is a directory" -- "$balloon" check "$tmp/dir.obj"
: > "$tmp/empty.ply"
expect empty_file 2 "empty" -- "$balloon" check "$tmp/empty.ply"
printf 'solid x\n' > "$tmp/liar.ply"
expect lying_extension 2 "starts with the line 'ply'" -- "$balloon" check "$tmp/liar.ply"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' > "$tmp/tri.obj"
expect open_triangle 1 "3 boundary edges" -- "$balloon" check "$tmp/tri.obj"
expect own_mesh 0 "verdict +valid envelope" -- "$balloon" check "$src/meshes/heart_foil.obj"
expect bad_repair 2 "--repair takes" -- "$balloon" check "$src/meshes/bear.obj" --repair glue
if [ -d "$real" ]; then
  expect corpus_capsule_refused 1 "try: --repair degenerate" -- "$balloon" check "$real/capsule.obj"
  expect corpus_capsule_repaired 0 "remove_degenerate: 200" -- "$balloon" check "$real/capsule.obj" --repair degenerate
  expect corpus_spot_json 0 '"valid": true' -- "$balloon" check "$real/spot_low_resolution.obj" --json
  expect corpus_cow_weld_blamed 1 "welding caused 1 more non-manifold edges" -- "$balloon" check "$real/cow.off"
else
  echo "skip corpus cases: $real is absent"
fi
exit $fail
