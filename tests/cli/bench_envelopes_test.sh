#!/usr/bin/env bash
# `balloon bench envelopes`: one row per valid envelope, its vertex count the importer's (an
# icosphere's from the SPEC's table), counts and costs positive and finite, the icosphere's ratio
# 1; an invalid mesh named on the command line is refused (exit 2), one found in a folder is listed
# as skipped with its defect.
# Usage: bench_envelopes_test.sh /path/to/balloon SOURCE_DIR
set -u
balloon="$(realpath "$1")"
src="$2"
fail=0
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
check() { local name="$1"; shift; if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fail=1; fi; }
# an open mesh (a tetrahedron without its fourth face) and a closed one, made here
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n' > "$tmp/open.obj"
mkdir -p "$tmp/meshes"
cp "$tmp/open.obj" "$tmp/meshes/open.obj"
cp "$src/meshes/bear.obj" "$tmp/meshes/bear.obj"
"$balloon" bench envelopes icosphere:2 "$src/meshes/bear.obj" --steps 3 --repeats 1 --csv "$tmp/t.csv" > "$tmp/out" 2>&1
check runs test $? -eq 0
check header grep -qx 'mesh,vertices,newton_per_step,cg_per_step,wall_ms_per_step,cpu_ms_per_step,cpu_us_per_vertex,ratio_to_icosphere,diverged' "$tmp/t.csv"
check two_rows test "$(wc -l < "$tmp/t.csv")" -eq 3
check icosphere_162_vertices_ratio_1 awk -F, '$1 == "icosphere:2" { f = ($2 == 162 && $8 == 1) } END { exit !f }' "$tmp/t.csv"
bear_vertices=$("$balloon" check "$src/meshes/bear.obj" 2>&1 | sed -n 's/.*size *\([0-9]*\) vertices.*/\1/p')
check bear_vertices_as_check_says awk -F, -v n="$bear_vertices" '$1 == "bear.obj" { f = (n > 0 && $2 == n) } END { exit !f }' "$tmp/t.csv"
check positive_finite awk -F, 'NR > 1 { for (c = 3; c <= 8; ++c) if (!($c + 0 > 0) || $c ~ /nan|inf/) bad = 1; if ($9 != 0) bad = 1 } END { exit bad }' "$tmp/t.csv"
"$balloon" bench envelopes "$tmp/open.obj" --steps 1 --repeats 1 > "$tmp/open_out" 2>&1
check named_invalid_refused test $? -eq 2
check names_the_defect grep -q 'boundary edges' "$tmp/open_out"
(cd "$tmp" && BALLOON_REAL_MESHES=/nonexistent "$balloon" bench envelopes --steps 1 --repeats 1 > "$tmp/dir_out" 2>&1)
check folder_runs test $? -eq 0
# meshes/ is the working directory's: the icosphere, then bear.obj; open.obj listed as skipped
check folder_icosphere grep -q '^icosphere:3 ' "$tmp/dir_out"
check folder_bear grep -q '^bear.obj  *2562 ' "$tmp/dir_out"
check folder_skips_open grep -q '^  open.obj: 3 boundary edges' "$tmp/dir_out"
exit $fail
