#!/usr/bin/env bash
# `balloon simulate` as a user runs it: the default scene, scenes from files, bad input, divergence.
# Usage: simulate_cli_test.sh /path/to/balloon
set -u
balloon="$1"
fail=0
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
check() {  # check NAME CONDITION-COMMAND...
  local name="$1"; shift
  if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fail=1; fi
}
run() {  # run WANT_STATUS OUTFILE -- command...
  local want="$1" outfile="$2"; shift 3
  "$@" >"$outfile" 2>&1
  local status=$?
  [ "$status" -eq "$want" ] || { echo "  exit $status, wanted $want:"; sed 's/^/  | /' "$outfile" | head -20; return 1; }
}

# 1. The default scene: inflates until it pops, rising as it swells.
check default_runs run 0 "$tmp/default.log" -- "$balloon" simulate --out "$tmp/default"
check default_report grep -q "POPPED at t =" "$tmp/default.log"
check default_summary grep -q '"status": "popped"' "$tmp/default/summary.json"
check default_series test "$(wc -l < "$tmp/default/timeseries.csv")" -gt 100
check default_frames test -f "$tmp/default/frame_000010.ply"
check default_no_nan bash -c "! grep -qi 'nan' '$tmp/default/timeseries.csv'"
check default_rises awk -F, 'NR > 1 { z = $10 } END { exit !(z > 1.0) }' "$tmp/default/timeseries.csv"
check frame_is_valid_envelope "$balloon" check "$tmp/default/frame_000010.ply" --no-self-intersections
check quiet_is_silent bash -c "[ -z \"\$('$balloon' simulate --quiet --out '$tmp/quiet' 2>&1)\" ]"

# 2. Printing the scene, and running it back from a file.
check print_scene run 0 "$tmp/scene.json" -- "$balloon" simulate --print-scene
check scene_file_runs run 0 "$tmp/again.log" -- "$balloon" simulate "$tmp/scene.json" --quiet --out "$tmp/again"
check same_result cmp <(grep -v wall_time "$tmp/default/summary.json" | grep -v '"scene"' | grep -v out_dir) \
                      <(grep -v wall_time "$tmp/again/summary.json" | grep -v '"scene"' | grep -v out_dir)

# 3. Bad input: one clear message, exit 2.
check missing_scene run 2 "$tmp/m.log" -- "$balloon" simulate "$tmp/nope.json"
check missing_scene_msg grep -q "no such scene file" "$tmp/m.log"
printf '{"gas": {"fil": 1}}' > "$tmp/unknown.json"
check unknown_key run 2 "$tmp/u.log" -- "$balloon" simulate "$tmp/unknown.json" --out "$tmp/u"
check unknown_key_msg grep -q "'gas.fil' is not a known key" "$tmp/u.log"
check unknown_key_wrote_nothing test ! -e "$tmp/u/summary.json"
printf '{"envelope": {"mesh": "missing.obj"}}' > "$tmp/nomesh.json"
check missing_mesh run 2 "$tmp/nm.log" -- "$balloon" simulate "$tmp/nomesh.json" --out "$tmp/nm"
check missing_mesh_msg grep -q "missing.obj: no such file" "$tmp/nm.log"
printf '{"solver": {"dt": -1}}' > "$tmp/neg.json"
check negative_dt run 2 "$tmp/n.log" -- "$balloon" simulate "$tmp/neg.json"
check negative_dt_msg grep -q "'solver.dt' must be > 0" "$tmp/n.log"
check unwritable_out run 2 "$tmp/w.log" -- "$balloon" simulate --out /proc/balloon-out

# 4. Explicit Euler far past its stability limit: the divergence message, and no NaN written.
cat > "$tmp/explode.json" <<'JSON'
{"envelope": {"mesh": "icosphere:2"}, "gas": {"inflow": 0, "fill": {"overpressure": 2000}},
 "solver": {"integrator": "explicit_euler", "dt": 0.002, "duration": 1.0}}
JSON
check diverges run 3 "$tmp/x.log" -- "$balloon" simulate "$tmp/explode.json" --out "$tmp/x"
check diverge_msg grep -q "explicit_euler diverged" "$tmp/x.log"
check diverge_limit_msg grep -q "stability limit" "$tmp/x.log"
check diverge_summary grep -q '"status": "diverged"' "$tmp/x/summary.json"
check diverge_no_nan bash -c "! grep -qi 'nan\|inf' '$tmp/x/timeseries.csv'"
# 5. Pictures: frames as PNG, and balloon render against a rest mesh.
printf '{"envelope": {"mesh": "icosphere:2"}, "solver": {"duration": 0.02}, "output": {"frame_every": 5}}' > "$tmp/pic.json"
check render_frames run 0 "$tmp/p.log" -- "$balloon" simulate "$tmp/pic.json" --render --quiet --out "$tmp/pic"
check render_png_written bash -c "head -c 8 '$tmp/pic/frame_000001.png' | od -An -tx1 | grep -q '89 50 4e 47'"
check render_cmd run 0 "$tmp/r.log" -- "$balloon" render "$tmp/pic/frame_000002.ply" --rest icosphere:2 --out "$tmp/r.png"
check render_cmd_png test -s "$tmp/r.png"
check render_wrong_rest run 2 "$tmp/rw.log" -- "$balloon" render "$tmp/pic/frame_000002.ply" --rest icosphere:3 --out "$tmp/rw.png"
check render_wrong_rest_msg grep -q "other faces" "$tmp/rw.log"
check render_wrong_rest_nothing test ! -e "$tmp/rw.png"

# 9. Drag far stiffer than dt (scenes/thistle_gust.json: a 1 g balloon, drag time 12 ms, dt 50 ms):
# implicit Euler takes the drag at the new velocity, so the run completes and the balloon drifts
# with the 15 m/s wind (the steady state: no horizontal drag once it moves with the air). With the
# drag taken at the step's start, the same scene diverged at its third step.
if [ -n "${2:-}" ]; then
  check stiff_drag_runs run 0 "$tmp/g.log" -- "$balloon" simulate "$2/scenes/thistle_gust.json" --quiet --out "$tmp/gust"
  check stiff_drag_drifts_with_wind awk -F, 'NR > 1 { vx = $11 } END { exit !(vx > 14.85 && vx < 15.15) }' "$tmp/gust/timeseries.csv"
else
  echo "FAIL stiff_drag: no source folder given"; fail=1
fi
# 10. A latex membrane (material.model "latex": Gent fitted to Treloar) filled by an inflow: the
# gauge pressure peaks where the thin-sphere law of that Gent rubber does (maximised here over
# lambda in awk: 1001.0 Pa at 1.391 for R0 0.1 m, H0 0.2 mm; level 3 is 0.4% off the law), then
# the balloon runs away and pops at a triangle's principal stretch.
cat > "$tmp/latex.json" <<'JSON'
{"envelope": {"mesh": "icosphere:3", "radius": 0.1, "mass": 0.003},
 "material": {"model": "latex", "thickness": 2.0e-4, "pop_stretch": 1.6},
 "gas": {"inflow": 1.0}, "solver": {"dt": 0.004, "duration": 2.0}, "output": {"frame_every": 0}}
JSON
check latex_runs run 0 "$tmp/latex.log" -- "$balloon" simulate "$tmp/latex.json" --quiet --out "$tmp/latex"
check latex_pops_at_triangle grep -q '"triangle": [0-9]' "$tmp/latex/summary.json"
check latex_no_edge grep -q '"edge": -1' "$tmp/latex/summary.json"
check latex_peak_gauge awk -F, 'BEGIN { mu = 401.2e3; jm = 172.7; H = 2e-4; R = 0.1; law = 0
  for (l = 1.0; l < 3; l += 1e-4) { P = mu * (l - l^-5) / (1 - (2 * l * l + l^-4 - 3) / jm); g = 2 * H * P / (R * l * l); if (g > law) law = g } }
  NR > 1 && $5 > peak { peak = $5 }
  END { printf "  peak gauge %.1f Pa, law %.1f Pa\n", peak, law; exit !(peak > law * 0.997 && peak < law * 1.01) }' "$tmp/latex/timeseries.csv"

# 11. Several bodies with --render: one frame (and one picture) holds every body, each vertex
# tagged with its body (PLY property `body`: 42 vertices of each level-1 icosphere).
cat > "$tmp/two.json" <<'JSON'
{"bodies": [{"envelope": {"mesh": "icosphere:1", "position": [-0.4, 0, 0]}, "gas": {"inflow": 0, "fill": {"overpressure": 500}}},
            {"envelope": {"mesh": "icosphere:1", "position": [0.4, 0, 0]}, "gas": {"inflow": 0, "fill": {"overpressure": 900}}}],
 "connections": [{"bodies": [0, 1], "conductance": 1e-6}],
 "solver": {"duration": 0.02}, "output": {"frame_every": 5, "frame_format": "ply_ascii"}}
JSON
check bodies_render_runs run 0 "$tmp/two.log" -- "$balloon" simulate "$tmp/two.json" --render --quiet --out "$tmp/two"
check bodies_render_png bash -c "head -c 8 '$tmp/two/frame_000001.png' | od -An -tx1 | grep -q '89 50 4e 47'"
check bodies_frame_vertices grep -q "element vertex 84" "$tmp/two/frame_000001.ply"
check bodies_frame_body_property grep -q "property int body" "$tmp/two/frame_000001.ply"
check bodies_frame_tags awk '/^end_header/ { body = 1; next } body && NF >= 8 && n < 84 { count[$NF]++; n++ }
  END { exit !(count[0] == 42 && count[1] == 42) }' "$tmp/two/frame_000001.ply"

# 12. The frame formats people open (docs/formats.md): a ParaView collection of VTU frames, a Blender
# point cache with its mesh, glTF binaries; balloon render draws a .vtu frame coloured by its own
# strain, and a .glb frame against its rest mesh; balloon equilibrium writes its state as .vtu.
for fmt in vtu pc2 glb; do
  printf '{"envelope": {"mesh": "icosphere:2"}, "solver": {"duration": 0.02}, "output": {"frame_every": 5, "frame_format": "%s"}}' "$fmt" > "$tmp/$fmt.json"
  check "format_${fmt}_runs" run 0 "$tmp/$fmt.log" -- "$balloon" simulate "$tmp/$fmt.json" --quiet --out "$tmp/$fmt"
done
check format_vtu_files test -f "$tmp/vtu/frame_000002.vtu" -a -f "$tmp/vtu/frames.pvd"
check format_vtu_pvd_lists_3 test "$(grep -c '<DataSet ' "$tmp/vtu/frames.pvd")" -eq 3
check format_pc2_files bash -c "[ \"\$(ls '$tmp/pc2')\" = \"\$(printf 'envelope.obj\nframes.pc2\nsummary.json\ntimeseries.csv')\" ]"
check format_pc2_header bash -c "head -c 12 '$tmp/pc2/frames.pc2' | tr -d '\\000' | grep -qx POINTCACHE2"
check format_pc2_samples test "$(od -An -t d4 -j 28 -N 4 "$tmp/pc2/frames.pc2" | tr -d ' ')" -eq 3
check format_pc2_size test "$(stat -c %s "$tmp/pc2/frames.pc2")" -eq $((32 + 3 * 162 * 12))
check format_pc2_envelope_valid "$balloon" check "$tmp/pc2/envelope.obj" --no-self-intersections
check format_glb_valid "$balloon" check "$tmp/glb/frame_000002.glb" --no-self-intersections
check render_vtu run 0 "$tmp/rv.log" -- "$balloon" render "$tmp/vtu/frame_000002.vtu" --out "$tmp/rv.png"
check render_vtu_own_strain grep -q "(the file's point data)" "$tmp/rv.log"
check render_vtu_png bash -c "head -c 8 '$tmp/rv.png' | od -An -tx1 | grep -q '89 50 4e 47'"
check render_glb run 0 "$tmp/rg.log" -- "$balloon" render "$tmp/glb/frame_000002.glb" --rest icosphere:2 --out "$tmp/rg.png"
check render_glb_strain grep -q "strain 0.0" "$tmp/rg.log"
printf '{"envelope": {"mesh": "icosphere:2"}, "gas": {"inflow": 0, "fill": {"overpressure": 1000}}, "output": {"frame_format": "vtu"}}' > "$tmp/eq_vtu.json"
check equilibrium_vtu run 0 "$tmp/eqv.log" -- "$balloon" equilibrium "$tmp/eq_vtu.json" --out "$tmp/eqv"
check equilibrium_vtu_file "$balloon" check "$tmp/eqv/equilibrium.vtu" --no-self-intersections

exit $fail
