#!/usr/bin/env bash
# `balloon bench` runs end to end (small levels), writes its CSVs and charts, and the stability
# bisection agrees with the 2/omega_max estimate for the symplectic integrators.
# Usage: bench_cli_test.sh /path/to/balloon
set -u
balloon="$1"
fail=0
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
check() { local name="$1"; shift; if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fail=1; fi; }
quiet() { "$@" >>"$tmp/log" 2>&1 || { tail -20 "$tmp/log"; return 1; }; }
check integrators_runs quiet "$balloon" bench integrators --min-level 1 --max-level 1 --quick --out "$tmp/b"
for f in integrators_inflation.csv integrators_rising.csv stability.csv integrators_inflation.png integrators_rising.png stability.png; do
  check "wrote $f" test -s "$tmp/b/$f"
done
check png_signature bash -c "head -c 8 '$tmp/b/stability.png' | od -An -tx1 | grep -q '89 50 4e 47'"
check symplectic_limit_matches_estimate awk -F, '$2 == "symplectic_euler" { found = 1; if ($5 < 0.8 || $5 > 1.25) bad = 1 } END { exit !(found && !bad) }' "$tmp/b/stability.csv"
check explicit_euler_below_symplectic awk -F, '$2 == "explicit_euler" { e = $5 } $2 == "symplectic_euler" { s = $5 } END { exit !(e < 0.5 * s) }' "$tmp/b/stability.csv"
check implicit_converges awk -F, '$2 == "implicit_euler" && $7 == "ok" { n++; if ($6 > 1e-6) bad = 1 } END { exit !(n > 0 && !bad) }' "$tmp/b/integrators_inflation.csv"
# Where methods fail: each case's outcome is the physics docs/study.md states, not a number copied.
check failures_runs quiet "$balloon" bench failures --out "$tmp/f"
row() { grep -F "$1" "$tmp/f/failures.csv" | grep -F ",$2,"; }
check explicit_euler_undamped_fails bash -c "$(declare -f row); tmp='$tmp'; row 'undamped' explicit_euler | grep -Eq ',(popped|diverged),'"
check symplectic_undamped_runs bash -c "$(declare -f row); tmp='$tmp'; row 'undamped' symplectic_euler | grep -q ',ok,'"
check stiff_beyond_limit_diverges bash -c "$(declare -f row); tmp='$tmp'; row 'stiff springs' symplectic_euler | grep -q ',diverged,'"
check stiff_implicit_runs bash -c "$(declare -f row); tmp='$tmp'; row 'stiff springs' implicit_euler | grep -q ',ok,'"
check slack_explicit_pops bash -c "$(declare -f row); tmp='$tmp'; row 'slack rest shape' symplectic_euler | grep -q ',popped,'"
check slack_implicit_inflates bash -c "$(declare -f row); tmp='$tmp'; row 'slack rest shape' implicit_euler | grep -q ',ok,'"
check step_runs quiet "$balloon" bench step --level 2 --repeats 1
# bench scaling: one row per level and integrator, with the vertex counts of the levels, positive
# finite timings, and a per-vertex ratio of 1 at the reference level (the smallest, below level 4)
check scaling_runs quiet "$balloon" bench scaling --min-level 2 --max-level 3 --repeats 1 --batch-seconds 0.01 --out "$tmp/s"
check scaling_png test -s "$tmp/s/scaling.png"
check scaling_header bash -c "head -1 '$tmp/s/scaling.csv' | grep -qx 'level,vertices,integrator,threads,dt,dt_over_limit,batches,steps_per_batch,ms_per_step,ms_per_sim_second,us_per_vertex_step,per_vertex_ratio,ratio_level,newton_per_step,cg_per_step'"
check scaling_rows awk -F, 'function pos(x) { return x ~ /^[0-9.]+(e[-+]?[0-9]+)?$/ && x + 0 > 0 }
  NR > 1 { n++; seen[$1 "," $3] = 1
    if (!pos($5) || !pos($9) || !pos($10) || !pos($11) || !pos($12)) bad = 1
    if (($1 == 2 && $2 != 162) || ($1 == 3 && $2 != 642) || $13 != 2) bad = 1
    if ($1 == 2 && ($12 < 0.999 || $12 > 1.001)) bad = 1
    if ($3 == "implicit_euler" ? ($6 != 0 || $14 <= 0) : ($6 <= 0 || $6 > 1)) bad = 1 }
  END { exit !(n == 8 && length(seen) == 8 && !bad) }' "$tmp/s/scaling.csv"
check scaling_level_out_of_range bash -c "! '$balloon' bench scaling --max-level 8 --out '$tmp/s8' >/dev/null 2>&1 && ! test -e '$tmp/s8/scaling.csv'"
# bench threads: the thread count changes no coordinate (fixed chunks), and 1 thread is the baseline
check threads_runs quiet "$balloon" bench threads --level 2 --threads 1,2,3 --repeats 2 --batch-seconds 0.002 --out "$tmp/t"
check threads_png test -s "$tmp/t/threads.png"
check threads_identical awk -F, 'NR > 1 { n++; if ($11 != 0) bad = 1; if ($5 == 1 && $10 != 1) bad = 1; if (!($9 > 0)) bad = 1 }
  END { exit !(n == 12 && !bad) }' "$tmp/t/threads.csv"
# --append keeps the other wait policy's rows and replaces this one's
check threads_append quiet env OMP_WAIT_POLICY=passive "$balloon" bench threads --level 1 --threads 1,2 --repeats 1 --batch-seconds 0.002 --append --out "$tmp/t"
check threads_append_rows awk -F, 'NR > 1 { n[$12]++; if ($11 != 0) bad = 1 } END { exit !(n["default"] == 12 && n["passive"] == 8 && !bad) }' "$tmp/t/threads.csv"
check silhouette_runs quiet "$balloon" bench silhouette --level 2 --repeats 1
exit $fail
