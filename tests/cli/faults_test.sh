#!/usr/bin/env bash
# Faults during a run: SIGINT/SIGTERM leave complete files and an "interrupted" summary; the same
# scene on the same build gives byte-identical outputs twice.
# Usage: faults_test.sh /path/to/balloon
set -u
balloon="$1"
fail=0
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
check() { local name="$1"; shift; if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fail=1; fi; }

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
  check "sig$sig series ends at the summary's time" bash -c "
    t_csv=\$(tail -1 '$out/timeseries.csv' | cut -d, -f1)
    t_sum=\$(grep '\"simulated_time\"' '$out/summary.json' | grep -o '[0-9][0-9.e+-]*' | tail -1)
    awk -v a=\"\$t_csv\" -v b=\"\$t_sum\" 'BEGIN { exit !((a - b) < 1e-6 && (b - a) < 1e-6) }'"
  frames=0; bad=0
  for f in "$out"/frame_*.ply; do
    frames=$((frames + 1))
    "$balloon" check "$f" --no-self-intersections >/dev/null || bad=$((bad + 1))
  done
  check "sig$sig $frames frames, all complete" test "$frames" -gt 1 -a "$bad" -eq 0
done

printf '{"solver": {"duration": 0.4}, "output": {"frame_every": 40}, "drag": {"area": "silhouette"}, "world": {"wind": [1, 0, 0]}}' > "$tmp/short.json"
"$balloon" simulate "$tmp/short.json" --quiet --out "$tmp/a"
"$balloon" simulate "$tmp/short.json" --quiet --out "$tmp/b"
check "deterministic time series" cmp -s "$tmp/a/timeseries.csv" "$tmp/b/timeseries.csv"
same=1
for f in "$tmp"/a/frame_*.ply; do cmp -s "$f" "$tmp/b/$(basename "$f")" || same=0; done
check "deterministic frames" test "$same" -eq 1
check "deterministic summary (but wall time)" cmp -s <(grep -v -e wall_time -e out_dir "$tmp/a/summary.json") <(grep -v -e wall_time -e out_dir "$tmp/b/summary.json")
exit $fail
