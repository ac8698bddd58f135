#!/usr/bin/env bash
# `balloon check` as a user runs it: exit codes, the report, the messages for bad input.
# Usage: check_cli_test.sh /path/to/balloon SOURCE_DIR [corpus]
# Without "corpus": the cases that need nothing but the source tree (CTest: cli.check).
# With "corpus": the cases on the real-mesh corpus ($BALLOON_REAL_MESHES, or ../shared/meshes/real
# next to the source tree); exits 77 where it is absent, which CTest (cli.check_corpus,
# SKIP_RETURN_CODE 77) reports as skipped.
set -u
balloon="$1"
src="${2:-}"
part="${3:-main}"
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
if [ "$part" = corpus ]; then
  if [ ! -d "$real" ]; then
    echo "SKIPPED: the real-mesh corpus is not at $real (set BALLOON_REAL_MESHES)"
    exit 77
  fi
  expect corpus_capsule_refused 1 "try: --repair degenerate" -- "$balloon" check "$real/capsule.obj"
  expect corpus_capsule_repaired 0 "remove_degenerate: 200" -- "$balloon" check "$real/capsule.obj" --repair degenerate
  expect corpus_spot_json 0 '"valid": true' -- "$balloon" check "$real/spot_low_resolution.obj" --json
  expect corpus_cow_weld_blamed 1 "welding caused 1 more non-manifold edges" -- "$balloon" check "$real/cow.off"
  # cow.off as stored is closed and outward but intersects itself (118 pairs): without the
  # self-intersection test it must not be called a valid envelope outright.
  expect corpus_cow_pairs 1 "self-intersecting pairs 118" -- "$balloon" check "$real/cow.off" --no-weld
  expect corpus_cow_unchecked 1 "NOT a valid envelope \(1 defect kinds; self-intersections not checked\)" -- "$balloon" check "$real/cow.off" --no-weld --no-self-intersections
  exit $fail
fi
expect valid_icosphere 0 "verdict +valid envelope$" -- "$balloon" check icosphere:3
expect json_report 0 '"valid": true' -- "$balloon" check icosphere:2 --json
expect json_counts 0 '"boundary_edges": 0' -- "$balloon" check icosphere:2 --json
expect json_checked 0 '"self_intersections_checked": true' -- "$balloon" check icosphere:2 --json
expect json_pairs 0 '"self_intersecting_pairs": 0' -- "$balloon" check icosphere:2 --json
expect json_verdict 0 '"verdict": "valid envelope"' -- "$balloon" check icosphere:2 --json
# --no-self-intersections: the verdict and the JSON say the test did not run; no -1 anywhere.
expect unchecked_verdict 0 "verdict +valid envelope \(self-intersections not checked\)$" -- "$balloon" check icosphere:2 --no-self-intersections
expect unchecked_checks_line 0 "self-intersecting pairs not checked \|" -- "$balloon" check icosphere:2 --no-self-intersections
expect unchecked_json_flag 0 '"self_intersections_checked": false' -- "$balloon" check icosphere:2 --json --no-self-intersections
expect unchecked_json_pairs 0 '"self_intersecting_pairs": null' -- "$balloon" check icosphere:2 --json --no-self-intersections
expect unchecked_json_verdict 0 '"verdict": "valid envelope \(self-intersections not checked\)"' -- "$balloon" check icosphere:2 --json --no-self-intersections
out="$("$balloon" check icosphere:2 --no-self-intersections 2>&1; "$balloon" check icosphere:2 --json --no-self-intersections 2>&1)"
if grep -qE -- "pairs -1|: -1,?$|verdict +valid envelope$" <<<"$out"; then
  echo "FAIL unchecked_no_claim: the unchecked report prints -1 or the plain verdict"; echo "$out"; fail=1
else
  echo "ok   unchecked_no_claim"
fi
expect help_exit_status 0 "with --no-self-intersections: none among the" -- "$balloon" check --help
expect level_out_of_range 2 "out of range: use 0\.\.7" -- "$balloon" check icosphere:9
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
expect open_triangle_unchecked 1 "NOT a valid envelope \(1 defect kinds; self-intersections not checked\)" -- "$balloon" check "$tmp/tri.obj" --no-self-intersections
# A closed, outward cube whose corner (1,1,1) is pushed through the bottom to (0.5,0.5,-0.5):
# one component, manifold, positive volume, 6 pairs of faces crossing. Only the
# self-intersection test refuses it, so without the test the verdict must say it did not run.
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 0.5 0.5 -0.5\n' > "$tmp/dent.obj"
printf 'f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\nf 3 5 7\nf 2 4 6\nf 4 8 6\n' >> "$tmp/dent.obj"
expect dent_refused 1 "6 pairs of faces intersect" -- "$balloon" check "$tmp/dent.obj"
expect dent_unchecked 0 "verdict +valid envelope \(self-intersections not checked\)$" -- "$balloon" check "$tmp/dent.obj" --no-self-intersections
expect dent_unchecked_json 0 '"self_intersections_checked": false' -- "$balloon" check "$tmp/dent.obj" --json --no-self-intersections
expect own_mesh 0 "verdict +valid envelope$" -- "$balloon" check "$src/meshes/heart_foil.obj"
expect bad_repair 2 "--repair takes" -- "$balloon" check "$src/meshes/bear.obj" --repair glue
exit $fail
