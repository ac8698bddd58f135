#!/usr/bin/python3
"""Every Catch2 test case is run by exactly one CTest entry, and every entry runs at least one.

Usage: check_ctest_coverage.py CTEST BUILD_DIR BINARY [BINARY ...]

catch_discover_tests turns each test name into a CTest entry whose argument is the name used as
a Catch2 filter. A name that CMake or Catch2 reads differently (a ';' splits it into two list
items, a leading '~' negates it, '*' is a wildcard, ...) gives an entry whose filter matches
nothing, or another test too. This asks each entry's own command which cases it selects
(the same arguments plus --list-test-names-only) and compares with each binary's full list.
It also requires '-w NoTests' on every entry (so a filter that matches nothing fails when run),
unique entry names, and no SKIP_RETURN_CODE on a Catch2 entry (Catch2 exits with the number of
failed assertions, so a code could turn failures into a skip).
"""
import collections
import json
import os
import subprocess
import sys


def listed(command):
    """Names of the test cases a Catch2 command line selects (stderr is not a name)."""
    out = subprocess.run(command + ["--list-test-names-only"], stdout=subprocess.PIPE,
                         stderr=subprocess.DEVNULL, text=True, check=False).stdout
    return [line for line in out.splitlines() if line.strip()]


def main():
    if len(sys.argv) < 4:
        print(__doc__)
        return 2
    ctest, build = sys.argv[1], sys.argv[2]
    binaries = {os.path.realpath(b) for b in sys.argv[3:]}
    shown = subprocess.run([ctest, "--show-only=json-v1"], cwd=build, stdout=subprocess.PIPE,
                           text=True, check=True).stdout
    entries = json.loads(shown)["tests"]
    runs = collections.defaultdict(collections.Counter)  # binary -> test case -> entries
    problems = []
    names = collections.Counter(entry["name"] for entry in entries)
    for name, count in names.items():
        if count > 1:
            problems.append(f"{count} CTest entries are named '{name}'")
    for entry in entries:
        command = entry.get("command") or []
        if not command or os.path.realpath(command[0]) not in binaries:
            continue
        args = command[1:]
        if not any(a in ("-w", "--warn") and i + 1 < len(args) and args[i + 1] == "NoTests"
                   for i, a in enumerate(args)):
            problems.append(f"entry '{entry['name']}' does not pass '-w NoTests': a filter that "
                            "matches nothing would pass")
        for prop in entry.get("properties", []):
            if prop.get("name") == "SKIP_RETURN_CODE":
                problems.append(f"entry '{entry['name']}' has SKIP_RETURN_CODE: use "
                                "SKIP_REGULAR_EXPRESSION (Catch2 exits with its failure count)")
        selected = listed(command)  # the entry's own command line, as CTest runs it
        if not selected:
            problems.append(f"entry '{entry['name']}' runs no test case")
        for name in selected:
            runs[os.path.realpath(command[0])][name] += 1
    cases = 0
    for binary in sorted(binaries):
        if not os.path.exists(binary):
            problems.append(f"{binary} is missing")
            continue
        every = listed([binary])
        cases += len(every)
        if not every:
            problems.append(f"{binary} lists no test case")
        for name in every:
            count = runs[binary][name]
            if count != 1:
                problems.append(f"{os.path.basename(binary)}: '{name}' is run by {count} CTest "
                                "entries (want exactly 1)")
        for name in runs[binary]:
            if name not in every:
                problems.append(f"{os.path.basename(binary)}: an entry runs '{name}', which the "
                                "binary does not list")
    for p in problems:
        print("FAIL", p)
    print(f"{cases} test cases in {len(binaries)} binaries, "
          f"{sum(sum(c.values()) for c in runs.values())} runs by CTest entries, "
          f"{len(problems)} problems")
    return 1 if problems or cases == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
