#!/usr/bin/env bash
# Builds the libFuzzer targets with clang-14 (ASan + UBSan) and runs each for a bounded time.
# Usage: tools/fuzz.sh [SECONDS_PER_TARGET]   (default 60)
# Crashes are written to build-fuzz/crash-*; keep each one as a regression input in
# tests/fuzz/regressions/{mesh,scene}/ once fixed (io_tests replays them in every build).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
out="$root/build-fuzz"
mkdir -p "$out"
CXX="${CXX_FUZZ:-clang++-14}"
flags=(-std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -I"$root/include" -I"$root/src" -I/usr/include/eigen3)
common=("$root/src/errors.cpp" "$root/src/geometry/tri_mesh.cpp")
echo "fuzz: building targets with $CXX"
"$CXX" "${flags[@]}" "$root/tests/fuzz/fuzz_mesh.cpp" "$root/src/io/mesh_reader.cpp" "$root/src/io/assimp_reader.cpp" \
  "$root/src/io/vtu.cpp" "$root/src/geometry/weld.cpp" "${common[@]}" -lassimp -o "$out/fuzz_mesh" &
"$CXX" "${flags[@]}" "$root/tests/fuzz/fuzz_scene.cpp" "$root/src/io/scene.cpp" "$root/src/io/frame_format.cpp" \
  "$root/src/physics/membrane.cpp" "$root/src/physics/tether.cpp" "${common[@]}" -o "$out/fuzz_scene" &
wait
status=0
for target in mesh scene; do
  corpus="$out/corpus_$target"
  mkdir -p "$corpus"
  echo "fuzz: $target for $seconds s"
  if ! (cd "$out" && ASAN_OPTIONS=detect_leaks=1 ./fuzz_$target -max_total_time="$seconds" -max_len=8192 -timeout=10 \
          -rss_limit_mb=2048 -print_final_stats=1 "$corpus" "$root/tests/fuzz/seeds/$target" \
          "$root/tests/fuzz/regressions/$target" 2>&1 | tail -n 15); then
    echo "fuzz: $target FOUND A FAILURE (see $out/crash-* or leak-* / timeout-*)"
    status=1
  fi
done
exit $status
