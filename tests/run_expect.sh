#!/usr/bin/env bash
# Runs a command and passes only when it exits 0 AND its output matches a pattern
# (CTest's PASS_REGULAR_EXPRESSION alone ignores the exit status).
# Usage: run_expect.sh EXTENDED_REGEX -- command [args...]
set -u
if [ "$#" -lt 3 ] || [ "$2" != "--" ]; then echo "usage: run_expect.sh REGEX -- command [args...]"; exit 2; fi
pattern="$1"
shift 2
out="$("$@" 2>&1)"
status=$?
printf '%s\n' "$out"
if [ "$status" -ne 0 ]; then echo "FAIL: '$1' exited $status"; exit 1; fi
if ! grep -qE -- "$pattern" <<<"$out"; then echo "FAIL: the output lacks /$pattern/"; exit 1; fi
echo "ok: exit 0 and /$pattern/ found"
