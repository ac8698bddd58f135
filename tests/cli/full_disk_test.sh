#!/usr/bin/env bash
# A run whose disk fills up, on small tmpfs mounts (root); where none can be mounted the test
# reports itself skipped (exit 77).
#  - 300 KB: the disk fills while the run writes its 6th frame. The run has started, so it is a
#    failed run (exit 4): the frames already written stay complete, and the series and the summary
#    ("failed", with the system's message) end at the last good state. No temporary file is left.
#  - 40 KB: not even the first frame (53 KB) fits, before the first step: exit 2, one message,
#    nothing written but the empty output directory.
set -u
balloon="$1"
mnt="$(mktemp -d)"
if ! mount -t tmpfs -o size=300k tmpfs "$mnt" 2>/dev/null; then
  echo "SKIPPED: cannot mount a small tmpfs here (needs root); the full-disk case is not checked"
  rmdir "$mnt"; exit 77
fi
tiny="$(mktemp -d)"
if ! mount -t tmpfs -o size=40k tmpfs "$tiny" 2>/dev/null; then
  umount "$mnt"; rmdir "$mnt" "$tiny"
  echo "SKIPPED: cannot mount a second small tmpfs here"; exit 77
fi
trap 'umount "$mnt" "$tiny"; rmdir "$mnt" "$tiny"' EXIT
fail=0
no_temporaries() { if ls -A "$1" | grep -q '^\.'; then echo "FAIL temporary files left in $1: $(ls -A "$1")"; fail=1; fi; }

# 1. The disk fills mid-run.
out="$("$balloon" simulate --quiet --out "$mnt/run" 2>&1)"; status=$?
run="$mnt/run"
[ "$status" -eq 4 ] || { echo "FAIL exit $status, wanted 4: $out"; fail=1; }
[ -z "$out" ] || { echo "FAIL --quiet printed: $out"; fail=1; }
no_temporaries "$run"
grep -q '"status": "failed"' "$run/summary.json" || { echo "FAIL the summary does not say failed"; fail=1; }
grep '"message"' "$run/summary.json" | grep -q 'frame_000005.ply: write failed (No space left on device)' ||
  { echo "FAIL summary message: $(grep '"message"' "$run/summary.json")"; fail=1; }
awk -F, 'NF != 15 { bad = 1 } /nan|inf/ { bad = 1 } END { exit bad }' "$run/timeseries.csv" ||
  { echo "FAIL the series has incomplete or non-finite rows"; fail=1; }
t_csv=$(tail -1 "$run/timeseries.csv" | cut -d, -f1)
t_sum=$(grep '"simulated_time"' "$run/summary.json" | grep -o '[0-9][0-9.e+-]*' | tail -1)
awk -v a="$t_csv" -v b="$t_sum" 'BEGIN { exit !(a - b < 1e-9 && b - a < 1e-9 && b > 0) }' ||
  { echo "FAIL the series ends at t = $t_csv, the summary at $t_sum"; fail=1; }
frames=0
for f in "$run"/frame_*.ply; do
  [ -e "$f" ] || continue
  frames=$((frames + 1))
  "$balloon" check "$f" --no-self-intersections >/dev/null || { echo "FAIL $f is not a complete mesh"; fail=1; }
done
[ "$frames" -eq 5 ] || { echo "FAIL $frames frames, wanted the 5 that fit"; fail=1; }

# 2. The disk is full before the first step.
out2="$("$balloon" simulate --quiet --out "$tiny/run" 2>&1)"; status=$?
[ "$status" -eq 2 ] || { echo "FAIL tiny disk: exit $status, wanted 2"; fail=1; }
grep -q "frame_000000.ply: write failed (No space left on device)" <<<"$out2" || { echo "FAIL tiny disk message: $out2"; fail=1; }
[ "$(grep -c . <<<"$out2")" -eq 1 ] || { echo "FAIL tiny disk: more than one message: $out2"; fail=1; }
[ -z "$(ls -A "$tiny/run")" ] || { echo "FAIL tiny disk: files left: $(ls -A "$tiny/run")"; fail=1; }

[ $fail -eq 0 ] && echo "ok   full disk mid-run: exit 4, summary '$(grep '"message"' "$run/summary.json" | sed 's/^ *//')', $frames complete frames, series to t = $t_csv; full before the start: exit 2, '$out2', nothing written"
exit $fail
