#!/usr/bin/env bash
# Every row of docs/bad-input.md: what a user gives, the exit status and the message they see.
# Usage: bad_input_test.sh /path/to/balloon
set -u
balloon="$1"
fail=0
tmp="$(mktemp -d)"; trap 'chmod -R u+rwx "$tmp" 2>/dev/null; rm -rf "$tmp"' EXIT
row() {  # row NAME WANT_STATUS PATTERN -- command...
  local name="$1" want="$2" pattern="$3"; shift 4
  local out status
  out="$("$@" 2>&1)"; status=$?
  if [ "$status" -ne "$want" ]; then echo "FAIL $name: exit $status, wanted $want"; echo "$out" | head -5; fail=1; return; fi
  if ! grep -qE -- "$pattern" <<<"$out"; then echo "FAIL $name: no /$pattern/ in"; echo "$out" | head -5; fail=1; return; fi
  if [ "$(grep -c . <<<"$out")" -gt 12 ] && [ "$want" -eq 2 ]; then echo "FAIL $name: more than one short message"; fail=1; return; fi
  echo "ok   $name"
}
tetra='v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n'

# ---- meshes (balloon check) ----
: > "$tmp/empty.obj"
row mesh_empty_file 2 "empty.obj: the file is empty" -- "$balloon" check "$tmp/empty.obj"
"$balloon" check icosphere:1 >/dev/null  # (warm-up; also proves the binary runs)
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n' > "$tmp/trunc.ply"
head -c 30 /dev/zero >> "$tmp/trunc.ply"
row mesh_truncated_binary_ply 2 "truncated" -- "$balloon" check "$tmp/trunc.ply"
{ printf '%-80s' 'binary stl'; printf '\x0a\x00\x00\x00'; head -c 100 /dev/zero; } > "$tmp/trunc.stl"
row mesh_truncated_binary_stl 2 "promises 10 triangles.*truncated" -- "$balloon" check "$tmp/trunc.stl"
printf 'v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' > "$tmp/nan.obj"
row mesh_nan_coordinate 2 "nan.obj, line 1: a vertex coordinate is not finite" -- "$balloon" check "$tmp/nan.obj"
printf 'OFF\n3 1 0\n0 0 0\ninf 0 0\n0 1 0\n3 0 1 2\n' > "$tmp/inf.off"
row mesh_inf_coordinate 2 "inf.off, line 4: a vertex coordinate is not finite" -- "$balloon" check "$tmp/inf.off"
printf 'v 0 0 1e300\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' > "$tmp/huge.obj"
row mesh_1e300_coordinate 2 "1e\\+300, beyond the limit" -- "$balloon" check "$tmp/huge.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n' > "$tmp/range.obj"
row mesh_index_out_of_range 2 "line 4: face corner 99 refers to a vertex that does not exist|refers to vertex 99" -- "$balloon" check "$tmp/range.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\n' > "$tmp/nofaces.obj"
row mesh_zero_faces 1 "the mesh has no faces" -- "$balloon" check "$tmp/nofaces.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n' > "$tmp/two.obj"
row mesh_two_triangles 1 "4 boundary edges: the surface is open" -- "$balloon" check "$tmp/two.obj"
printf "$tetra"'f 2 3 4\n' > "$tmp/dupface.obj"
row mesh_duplicate_faces 1 "3 edges are shared by three or more faces" -- "$balloon" check "$tmp/dupface.obj"
printf 'v 1 0 0\nv 0.309 0.951 0\nv -0.809 0.588 0\nv -0.809 -0.588 0\nv 0.309 -0.951 0\nv 1 0 1\nv 0.309 0.951 1\nv -0.809 0.588 1\nv -0.809 -0.588 1\nv 0.309 -0.951 1\nf 5 4 3 2 1\nf 6 7 8 9 10\nf 1 2 7 6\nf 2 3 8 7\nf 3 4 9 8\nf 4 5 10 9\nf 5 1 6 10\n' > "$tmp/prism.obj"
row mesh_mixed_quads_and_ngons 0 "triangulate: 7 polygons" -- "$balloon" check "$tmp/prism.obj"
printf "$tetra" > "$tmp/liar.ply"
row mesh_lies_about_format 2 "liar.ply, line 1: a PLY file starts with the line 'ply'" -- "$balloon" check "$tmp/liar.ply"
mkdir "$tmp/folder.obj"
row mesh_directory 2 "is a directory" -- "$balloon" check "$tmp/folder.obj"
row mesh_missing_file 2 "no such file" -- "$balloon" check "$tmp/missing.obj"
printf "$tetra" > "$tmp/secret.obj"; chmod 000 "$tmp/secret.obj"; chmod o+x "$tmp"
if [ "$(id -u)" -ne 0 ]; then
  row mesh_unreadable_file 2 "cannot be opened for reading \\(Permission denied\\)" -- "$balloon" check "$tmp/secret.obj"
elif command -v setpriv >/dev/null; then
  row mesh_unreadable_file 2 "cannot be opened for reading \\(Permission denied\\)" -- setpriv --reuid=65534 --regid=65534 --clear-groups "$balloon" check "$tmp/secret.obj"
else
  echo "skip mesh_unreadable_file: running as root without setpriv"
fi
awk 'BEGIN { n = 709; print "OFF"; print n*n, 2*(n-1)*(n-1), 0;
             for (i = 0; i < n; i++) for (j = 0; j < n; j++) print i, j, 0;
             for (i = 0; i < n-1; i++) for (j = 0; j < n-1; j++) { a = i*n+j; print 3, a, a+1, a+n; print 3, a+1, a+n+1, a+n } }' > "$tmp/million.off"
row mesh_over_face_limit 2 "1002528 faces exceed the limit of 500000" -- "$balloon" check "$tmp/million.off" --max-faces 500000

# ---- scenes (balloon simulate) ----
printf '{\n  "solver": {\n    "dt": 0.001,\n  }\n}\n' > "$tmp/malformed.json"
row scene_malformed_json 2 "malformed.json, line 4, column 3: the scene is not valid JSON" -- "$balloon" simulate "$tmp/malformed.json" --out "$tmp/o1"
printf '{"solver": {"dtt": 0.001}}' > "$tmp/unknown.json"
row scene_unknown_key 2 "'solver.dtt' is not a known key here" -- "$balloon" simulate "$tmp/unknown.json" --out "$tmp/o2"
printf '{"material": {"k": "stiff"}}' > "$tmp/type.json"
row scene_wrong_type 2 "'material.k' must be a number, got a string" -- "$balloon" simulate "$tmp/type.json" --out "$tmp/o3"
printf '{"envelope": {"mesh": "nowhere.obj"}}' > "$tmp/nomesh.json"
row scene_missing_mesh_file 2 "nowhere.obj: no such file" -- "$balloon" simulate "$tmp/nomesh.json" --out "$tmp/o4"
printf '{"envelope": {"mass": -0.004}}' > "$tmp/negmass.json"
row scene_negative_mass 2 "'envelope.mass' must be > 0 kg" -- "$balloon" simulate "$tmp/negmass.json" --out "$tmp/o5"
printf '{"solver": {"dt": 0}}' > "$tmp/zerodt.json"
row scene_zero_dt 2 "'solver.dt' must be > 0 s" -- "$balloon" simulate "$tmp/zerodt.json" --out "$tmp/o6"
printf '{"material": {"pop_stretch": 1}}' > "$tmp/pop.json"
row scene_pop_stretch_not_above_1 2 "'material.pop_stretch' must exceed 1" -- "$balloon" simulate "$tmp/pop.json" --out "$tmp/o7"
printf '{"envelope": {"position": [0, 0, 90000]}, "ambient": {"model": "standard_atmosphere"}}' > "$tmp/space.json"
row scene_starts_outside_atmosphere 2 "'envelope.position' starts the envelope outside the air model: altitude 90000 m is above the range of the standard atmosphere \\(U.S. 1976, -5 km to 86 km" -- "$balloon" simulate "$tmp/space.json" --out "$tmp/o8"
row scene_missing_file 2 "no such scene file" -- "$balloon" simulate "$tmp/none.json"
row scene_unwritable_output 2 "/proc/balloon: cannot create the output directory" -- "$balloon" simulate --out /proc/balloon
for d in o1 o2 o3 o4 o5 o6 o7 o8; do
  if [ -e "$tmp/$d/summary.json" ] || [ -e "$tmp/$d/timeseries.csv" ]; then echo "FAIL bad scene $d wrote outputs"; fail=1; fi
done
exit $fail
