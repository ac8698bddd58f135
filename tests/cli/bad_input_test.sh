#!/usr/bin/env bash
# Every row of docs/bad-input.md: what a user gives, the exit status and the message they see.
# Usage: bad_input_test.sh /path/to/balloon [unreadable]
#   Without a second argument: every row but mesh_unreadable_file. With "unreadable": only that
#   row (CTest entry cli.bad_input_unreadable). It needs a user who cannot read a mode-000 file;
#   root can, so as root the row runs as nobody through setpriv (util-linux), and without setpriv
#   (or if nobody cannot run the binary) the script exits 77: CTest reports it skipped.
set -u
balloon="$1"
section="${2:-main}"
fail=0
tmp="$(mktemp -d)"; trap 'chmod -R u+rwx "$tmp" 2>/dev/null; rm -rf "$tmp"' EXIT
row() {  # row NAME WANT_STATUS PATTERN -- command...   (the output is kept in $tmp/out)
  local name="$1" want="$2" pattern="$3"; shift 4
  local out status
  "$@" > "$tmp/out" 2>&1; status=$?
  out="$(tr -d '\000' < "$tmp/out")"
  if [ "$status" -ne "$want" ]; then echo "FAIL $name: exit $status, wanted $want"; echo "$out" | head -5; fail=1; return; fi
  if ! grep -qE -- "$pattern" <<<"$out"; then echo "FAIL $name: no /$pattern/ in"; echo "$out" | head -5; fail=1; return; fi
  if [ "$(grep -c . <<<"$out")" -gt 12 ] && [ "$want" -eq 2 ]; then echo "FAIL $name: more than one short message"; fail=1; return; fi
  echo "ok   $name"
}
raw_free() {  # raw_free NAME: the last row's output (stdout and stderr) is printable ASCII and line feeds
  if LC_ALL=C grep -aqP '[^\x20-\x7e]' "$tmp/out"; then
    echo "FAIL $1: raw control or non-ASCII bytes reach the terminal:"; od -c "$tmp/out" | head -6; fail=1
  else
    echo "ok   $1: no raw bytes"
  fi
}
tetra='v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n'

# ---- mesh_unreadable_file: its own CTest entry (cli.bad_input_unreadable), skipped (77) when it cannot run ----
if [ "$section" = unreadable ]; then
  printf "$tetra" > "$tmp/secret.obj"; chmod 000 "$tmp/secret.obj"; chmod o+x "$tmp"
  as_user=()
  if [ -r "$tmp/secret.obj" ]; then  # root (CAP_DAC_OVERRIDE) reads a mode-000 file: drop to nobody
    if ! command -v setpriv >/dev/null; then
      echo "skip mesh_unreadable_file: running as root without setpriv (util-linux) to drop privileges"; exit 77
    fi
    as_user=(setpriv --reuid=65534 --regid=65534 --clear-groups)
    if ! "${as_user[@]}" "$balloon" --version >/dev/null 2>&1; then
      echo "skip mesh_unreadable_file: user nobody cannot run $balloon (a folder on its path is not searchable)"; exit 77
    fi
    if "${as_user[@]}" test -r "$tmp/secret.obj"; then
      echo "skip mesh_unreadable_file: even user nobody can read a mode-000 file here"; exit 77
    fi
  fi
  row mesh_unreadable_file 2 "cannot be opened for reading \\(Permission denied\\)" -- "${as_user[@]}" "$balloon" check "$tmp/secret.obj"
  exit $fail
fi
[ "$section" = main ] || { echo "unknown section '$section' (main or unreadable)"; exit 2; }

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
printf '<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" compressor="vtkZLibDataCompressor">\n' > "$tmp/zipped.vtu"
row mesh_vtu_compressed 2 "zipped.vtu: its data is compressed \\(vtkZLibDataCompressor\\), which balloon does not read; save it uncompressed" -- "$balloon" check "$tmp/zipped.vtu"
printf '<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0">\n' > "$tmp/poly.vtu"
row mesh_vtu_not_unstructured 2 "poly.vtu: is a VTK XML file of type 'PolyData'; balloon reads UnstructuredGrid" -- "$balloon" check "$tmp/poly.vtu"
# Hostile bytes: messages quote the file's bytes (and its name) printable, escaped as \x1b, \r, ...;
# raw_free then proves that no raw control byte reached stdout or stderr.
printf 'solid x\n\x1b[31mred\x00\xff\x91\r\nendsolid\n' > "$tmp/hostile.stl"
row mesh_hostile_bytes_stl 2 "hostile.stl, line 2: unexpected '\\\\x1b\\[31mred\\\\x00\\\\xff\\\\x91' in ASCII STL" -- "$balloon" check "$tmp/hostile.stl"
raw_free mesh_hostile_bytes_stl
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 \x1b]0;pwned\x07\n' > "$tmp/hostile.obj"
row mesh_hostile_bytes_obj 2 "line 4: face corner '\\\\x1b\\]0;pwned\\\\x07' is not a vertex index" -- "$balloon" check "$tmp/hostile.obj"
raw_free mesh_hostile_bytes_obj
printf 'ply\nformat ascii 1.0\n\x1b[2J\rcomment\nend_header\n' > "$tmp/hostile.ply"
row mesh_hostile_bytes_ply 2 "line 3: unknown header line '\\\\x1b\\[2J\\\\rcomment'" -- "$balloon" check "$tmp/hostile.ply"
raw_free mesh_hostile_bytes_ply
printf 'solid \x1b[31m\nendsolid\n' > "$tmp/named.stl"
row mesh_hostile_assimp_message 2 "assimp could not read it \\(.*\\\\x1b\\[31m" -- "$balloon" check "$tmp/named.stl" --reader assimp
raw_free mesh_hostile_assimp_message
: > "$tmp/evil"$'\x1b[31m\r'".obj"
row mesh_hostile_file_name 2 "evil\\\\x1b\\[31m\\\\r\\.obj: the file is empty" -- "$balloon" check "$tmp/evil"$'\x1b[31m\r'".obj"
raw_free mesh_hostile_file_name
row check_hostile_argument 2 "--reader: \\\\x1b\\[31m not in" -- "$balloon" check icosphere:1 --reader $'\x1b[31m'
raw_free check_hostile_argument

awk 'BEGIN { n = 709; print "OFF"; print n*n, 2*(n-1)*(n-1), 0;
             for (i = 0; i < n; i++) for (j = 0; j < n; j++) print i, j, 0;
             for (i = 0; i < n-1; i++) for (j = 0; j < n-1; j++) { a = i*n+j; print 3, a, a+1, a+n; print 3, a+1, a+n+1, a+n } }' > "$tmp/million.off"
row mesh_over_face_limit 2 "1002528 faces exceed the limit of 500000" -- "$balloon" check "$tmp/million.off" --max-faces 500000

# ---- scenes (balloon simulate) ----
printf '{\n  "solver": {\n    "dt": 0.001,\n  }\n}\n' > "$tmp/malformed.json"
row scene_malformed_json 2 "malformed.json, line 4, column 3: the scene is not valid JSON" -- "$balloon" simulate "$tmp/malformed.json" --out "$tmp/o1"
printf '{"solver": {"dtt": 0.001}}' > "$tmp/unknown.json"
row scene_unknown_key 2 "'solver.dtt' is not a known key here \\(known: after_pop, dt, duration, integrator, substeps, threads, tolerance\\)" -- "$balloon" simulate "$tmp/unknown.json" --out "$tmp/o2"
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
printf '{"solver": {"d\\u001b[31mt": 0.001}}' > "$tmp/hostile_key.json"
row scene_hostile_key 2 "'solver.d\\\\x1b\\[31mt' is not a known key here" -- "$balloon" simulate "$tmp/hostile_key.json" --out "$tmp/o8"
raw_free scene_hostile_key
printf '{"solver": \x1b[31m\xff}' > "$tmp/hostile_bytes.json"
row scene_hostile_bytes 2 "hostile_bytes.json, line 1, column 12: the scene is not valid JSON \\(syntax error while parsing value" -- "$balloon" simulate "$tmp/hostile_bytes.json" --out "$tmp/o9"
raw_free scene_hostile_bytes
printf '{"name": "\\u001b]0;pwned\\u0007", "envelope": {"mesh": "icosphere:\\u001b[5m"}}' > "$tmp/hostile_name.json"
row scene_hostile_name 2 "\\\\x1b\\]0;pwned\\\\x07: 'envelope.mesh': 'icosphere:\\\\x1b\\[5m' is not a mesh spec" -- "$balloon" simulate "$tmp/hostile_name.json" --out "$tmp/o10"
raw_free scene_hostile_name
row scene_hostile_name_printed 0 '"name": "\\u001b\]0;pwned\\u0007"' -- "$balloon" simulate "$tmp/hostile_name.json" --print-scene
raw_free scene_hostile_name_printed
printf '{"ambient": {"pressure": 101325, "temperature": 288.15, "density": 1.3}}' > "$tmp/air.json"
row scene_ambient_disagrees 2 "air.json: 'ambient.density' 1.3 kg/m\\^3 is 6.12% above what the ideal gas law gives .* give only two of ambient.pressure, ambient.temperature and ambient.density" -- "$balloon" simulate "$tmp/air.json" --out "$tmp/o11"
row scene_unwritable_output 2 "/proc/balloon: cannot create the output directory" -- "$balloon" simulate --out /proc/balloon
printf '{"output": {"frame_format": "gltf"}}' > "$tmp/format.json"
row scene_unknown_frame_format 2 "format.json: 'output.frame_format' must be one of glb, obj, pc2, ply, ply_ascii, vtu, got \"gltf\"" -- "$balloon" simulate "$tmp/format.json" --out "$tmp/o12"
for d in o1 o2 o3 o4 o5 o6 o7 o8 o9 o10 o11 o12; do
  if [ -e "$tmp/$d/summary.json" ] || [ -e "$tmp/$d/timeseries.csv" ]; then echo "FAIL bad scene $d wrote outputs"; fail=1; fi
done
exit $fail
