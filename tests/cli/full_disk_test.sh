#!/usr/bin/env bash
# A run whose disk fills up: one message, non-zero exit, no half-written file. Needs a small tmpfs
# (root); where none can be mounted the test reports itself skipped (exit 77).
set -u
balloon="$1"
mnt="$(mktemp -d)"
if ! mount -t tmpfs -o size=300k tmpfs "$mnt" 2>/dev/null; then
  echo "SKIPPED: cannot mount a small tmpfs here (needs root); the full-disk case is not checked"
  rmdir "$mnt"; exit 77
fi
trap 'umount "$mnt"; rmdir "$mnt"' EXIT
out="$("$balloon" simulate --quiet --out "$mnt/run" 2>&1)"; status=$?
fail=0
[ "$status" -eq 2 ] || { echo "FAIL exit $status, wanted 2"; fail=1; }
grep -q "No space left on device" <<<"$out" || { echo "FAIL message: $out"; fail=1; }
[ "$(grep -c . <<<"$out")" -le 3 ] || { echo "FAIL more than one message: $out"; fail=1; }
# No temporary (hidden) files, no summary; frames that exist are complete.
if ls -A "$mnt/run" | grep -q '^\.'; then echo "FAIL temporary files left: $(ls -A "$mnt/run")"; fail=1; fi
[ ! -e "$mnt/run/summary.json" ] || { echo "FAIL a summary was written"; fail=1; }
[ ! -e "$mnt/run/timeseries.csv" ] || { echo "FAIL a partial time series was written"; fail=1; }
for f in "$mnt"/run/frame_*.ply; do
  [ -e "$f" ] || continue
  "$balloon" check "$f" --no-self-intersections >/dev/null || { echo "FAIL $f is not a complete mesh"; fail=1; }
done
[ $fail -eq 0 ] && echo "ok   full disk: '$out'; $(ls "$mnt/run" | wc -l) complete frames kept"
exit $fail
