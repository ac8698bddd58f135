#!/usr/bin/env bash
# `balloon check` as a user runs it: exit codes, the report, the messages for bad input.
# Usage: check_cli_test.sh /path/to/balloon
set -u
balloon="$1"
fail=0
expect() {  # expect NAME WANT_STATUS PATTERN -- command...
  local name="$1" want="$2" pattern="$3"
  shift 4
  local out status
  out="$("$@" 2>&1)"
  status=$?
  if [ "$status" -ne "$want" ]; then
    echo "FAIL $name: exit $status, wanted $want"; echo "$out"; fail=1; return
  fi
  if ! grep -qE -- "$pattern" <<<"$out"; then
    echo "FAIL $name: output lacks /$pattern/"; echo "$out"; fail=1; return
  fi
  echo "ok   $name"
}
expect valid_icosphere 0 "verdict +valid envelope" -- "$balloon" check icosphere:3
expect json_report 0 '"valid": true' -- "$balloon" check icosphere:2 --json
expect json_counts 0 '"boundary_edges": 0' -- "$balloon" check icosphere:2 --json
expect level_out_of_range 2 "out of range: use 0\.\.6" -- "$balloon" check icosphere:9
expect bad_spec 2 "not a mesh spec" -- "$balloon" check icosphere:two
expect bad_radius 2 "radius" -- "$balloon" check icosphere:2 --radius -1
expect no_subcommand 2 "subcommand" -- "$balloon"
exit $fail
