#!/usr/bin/env bash
# Faults during a run: SIGINT/SIGTERM leave complete files and an "interrupted" summary; a run that
# fails after it started (it falls out of the standard atmosphere) exits 4 with a "failed" summary
# and its outputs up to the last good state; the same scene on the same build gives byte-identical
# outputs twice.
# Usage: faults_test.sh /path/to/balloon
set -u
balloon="$1"
fail=0
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
check() { local name="$1"; shift; if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fail=1; fi; }
series_ends_at_summary() {  # NAME DIR: the series' last row is at the summary's simulated_time
  check "$1 series ends at the summary's time" bash -c "
    t_csv=\$(tail -1 '$2/timeseries.csv' | cut -d, -f1)
    t_sum=\$(grep '\"simulated_time\"' '$2/summary.json' | grep -o '[0-9][0-9.e+-]*' | tail -1)
    awk -v a=\"\$t_csv\" -v b=\"\$t_sum\" 'BEGIN { exit !((a - b) < 1e-6 && (b - a) < 1e-6) }'"
}
frames_complete() {  # NAME DIR MIN: more than MIN frames, every one a complete, valid mesh
  local frames=0 bad=0 f
  for f in "$2"/frame_*.ply; do
    frames=$((frames + 1))
    "$balloon" check "$f" --no-self-intersections >/dev/null || bad=$((bad + 1))
  done
  check "$1 $frames frames, all complete" test "$frames" -gt "$3" -a "$bad" -eq 0
}

printf '{"gas": {"inflow": 0.01}, "solver": {"duration": 100}, "output": {"frame_every": 20, "series_every": 2}}' > "$tmp/long.json"
for sig in INT TERM; do
  out="$tmp/$sig"
  "$balloon" simulate "$tmp/long.json" --quiet --out "$out" &
  pid=$!
  # Signal only once the run loop is going (its first frame is on disk), then a little later.
  for _ in $(seq 1 300); do [ -e "$out/frame_000002.ply" ] && break; sleep 0.1; done
  sleep 0.5
  kill -s "$sig" "$pid"
  wait "$pid"; status=$?
  want=$([ "$sig" = INT ] && echo 130 || echo 143)
  check "sig$sig exit $want" test "$status" -eq "$want"
  check "sig$sig summary interrupted" grep -q '"status": "interrupted"' "$out/summary.json"
  check "sig$sig no temporary files" bash -c "! ls -A '$out' | grep -q '^\\.'"
  check "sig$sig series complete" awk -F, 'END { exit !(NF == 15) }' "$out/timeseries.csv"
  series_ends_at_summary "sig$sig" "$out"
  frames_complete "sig$sig" "$out" 1
done

# The same interruption with a point cache and a ParaView collection: frames.pc2 is put in place
# whole (its header counts every sample the file holds, one per frame of the summary), and
# frames.pvd lists exactly the frames on disk.
for fmt in pc2 vtu; do
  out="$tmp/int_$fmt"
  sed "s/\"frame_every\": 20/\"frame_every\": 20, \"frame_format\": \"$fmt\"/" "$tmp/long.json" > "$tmp/long_$fmt.json"
  "$balloon" simulate "$tmp/long_$fmt.json" --quiet --out "$out" &
  pid=$!
  # Signal once three frames are written (the cache grows under a hidden temporary name).
  for _ in $(seq 1 300); do
    if [ "$fmt" = vtu ]; then [ -e "$out/frame_000002.vtu" ] && break
    else [ "$(cat "$out"/.frames.pc2.* 2>/dev/null | wc -c)" -ge $((32 + 3 * 642 * 12)) ] && break; fi
    sleep 0.1
  done
  sleep 0.5
  kill -s INT "$pid"
  wait "$pid"; status=$?
  check "$fmt sigINT exit 130" test "$status" -eq 130
  check "$fmt sigINT summary interrupted" grep -q '"status": "interrupted"' "$out/summary.json"
  check "$fmt sigINT no temporary files" bash -c "! ls -A '$out' | grep -q '^\\.'"
  frames=$(grep '"frames":' "$out/summary.json" | grep -o '[0-9]*')
  check "$fmt sigINT $frames frames" test "$frames" -ge 2
  if [ "$fmt" = pc2 ]; then
    samples=$(od -An -t d4 -j 28 -N 4 "$out/frames.pc2" | tr -d ' ')
    check "pc2 sigINT header counts the $frames frames" test "$samples" = "$frames"
    check "pc2 sigINT size holds them" test "$(stat -c %s "$out/frames.pc2")" -eq $((32 + frames * 642 * 12))
  else
    check "vtu sigINT pvd lists the $frames frames" test "$(grep -c '<DataSet ' "$out/frames.pvd")" -eq "$frames"
    check "vtu sigINT every listed frame on disk" test "$(ls "$out" | grep -c '^frame_.*\.vtu$')" -eq "$frames"
    check "vtu sigINT pvd closed" bash -c "tail -1 '$out/frames.pvd' | grep -qx '</VTKFile>'"
  fi
done

# A balloon popped 0.5 m above the bottom of the standard atmosphere (-5 km) falls out of it: the
# run fails after it started (exit 4). The failing step is rolled back: the summary, the last
# series row and the last frame are the last state inside the atmosphere.
cat > "$tmp/fall.json" <<'JSON'
{"envelope": {"mesh": "icosphere:1", "position": [0, 0, -4999.5]}, "material": {"pop_stretch": 1.3},
 "gas": {"inflow": 3}, "ambient": {"model": "standard_atmosphere"},
 "solver": {"duration": 10, "after_pop": "continue"}, "output": {"frame_every": 50, "series_every": 10}}
JSON
fall="$tmp/fall"
"$balloon" simulate "$tmp/fall.json" --out "$fall" >"$tmp/fall.log" 2>&1; status=$?
check "fall exit 4" test "$status" -eq 4
check "fall report FAILED" grep -q "^result     FAILED after [0-9]* steps" "$tmp/fall.log"
check "fall report names the range" grep -q "below the range of the standard atmosphere (U.S. 1976, -5 km to 86 km geometric altitude)" "$tmp/fall.log"
check "fall summary failed" grep -q '"status": "failed"' "$fall/summary.json"
check "fall summary message" bash -c "grep '\"message\"' '$fall/summary.json' | grep -q 'the run stopped at t = .*: altitude -5000.* m is below the range of the standard atmosphere'"
check "fall popped first" bash -c "! grep -q '\"pop\": null' '$fall/summary.json'"
check "fall no temporary files" bash -c "! ls -A '$fall' | grep -q '^\.'"
# Every row complete and finite, times increasing, the last row inside the atmosphere (cz >= -5000)
# at the summary's time, before the scene's end (10 s), and below the start (it fell).
check "fall series complete, finite, increasing" awk -F, 'BEGIN { t = -1 } NR > 1 { if (NF != 15 || $0 ~ /nan|inf/ || $1 <= t) bad = 1; t = $1 } END { exit bad || NR < 10 }' "$fall/timeseries.csv"
check "fall series ends inside the atmosphere" awk -F, 'END { exit !($10 >= -5000 && $10 < -4999.9 && $1 > 0 && $1 < 10) }' "$fall/timeseries.csv"
series_ends_at_summary fall "$fall"
frames_complete fall "$fall" 2
# The same scene starting below the range is bad input: exit 2, one message, nothing written.
sed 's/-4999.5/-5000.5/' "$tmp/fall.json" > "$tmp/below.json"
"$balloon" simulate "$tmp/below.json" --out "$tmp/below" >"$tmp/below.log" 2>&1; status=$?
check "start below the range exit 2" test "$status" -eq 2
check "start below the range message" grep -q "'envelope.position' starts the envelope outside the air model: altitude -5000.5 m is below the range" "$tmp/below.log"
check "start below the range wrote nothing" bash -c "[ -z \"\$(ls -A '$tmp/below' 2>/dev/null)\" ]"

printf '{"solver": {"duration": 0.4}, "output": {"frame_every": 40}, "drag": {"area": "silhouette"}, "world": {"wind": [1, 0, 0]}}' > "$tmp/short.json"
"$balloon" simulate "$tmp/short.json" --quiet --out "$tmp/a"
"$balloon" simulate "$tmp/short.json" --quiet --out "$tmp/b"
check "deterministic time series" cmp -s "$tmp/a/timeseries.csv" "$tmp/b/timeseries.csv"
same=1
for f in "$tmp"/a/frame_*.ply; do cmp -s "$f" "$tmp/b/$(basename "$f")" || same=0; done
check "deterministic frames" test "$same" -eq 1
check "deterministic summary (but wall time)" cmp -s <(grep -v -e wall_time -e out_dir "$tmp/a/summary.json") <(grep -v -e wall_time -e out_dir "$tmp/b/summary.json")
exit $fail
