#!/usr/bin/env bash
# The installed package, used as other programs use it (issue 16). One mode per CTest entry:
#   install    cmake --install into BUILD/install-test; the tree has what it should and no more
#   cpp        examples/cpp built with find_package(balloon 0.2) against it; its numbers match the
#              installed `balloon simulate` on the same scene; a wrong version is refused
#   c          examples/c (C11, balloon::balloon_c) the same way
#   pkgconfig  examples/cpp/rise.cpp built with `pkg-config --cflags --libs balloon` only
#   python     the installed Python package (PYTHONPATH=P/lib/python3/dist-packages) the same way
#   readme     the README's C++, C and Python snippets, built against it and run from the source folder
#   rust       bindgen over the installed balloon.h, a Rust program linked to libballoon_c
#              (skipped, exit 77, where bindgen or rustc is missing)
# Usage: consumers_test.sh MODE BUILD_DIR SOURCE_DIR
set -euo pipefail
mode=$1 build=$(cd "$2" && pwd) src=$(cd "$3" && pwd)
prefix="$build/install-test"
work="$build/consumer-$mode"
fail() { echo "FAIL ($mode): $*" >&2; exit 1; }

# The scene every consumer runs: 200 symplectic steps of a level-2 balloon filling up.
scene() {
  cat > "$work/scene.json" <<'JSON'
{"name": "consumer", "envelope": {"mesh": "icosphere:2"}, "gas": {"fill": {"overpressure": 150}},
 "solver": {"integrator": "symplectic_euler", "dt": 1e-4, "duration": 0.02},
 "output": {"series_every": 1}}
JSON
}

# key's value in a `key value` listing
value() { awk -v k="$2" '$1 == k {print $2}' "$1"; }

# The installed command's state after the scene's 200 steps: the last row of its time series.
cli_reference() {
  "$prefix/bin/balloon" simulate "$work/scene.json" --out "$work/cli" > /dev/null
  local row
  row=$(tail -n 1 "$work/cli/timeseries.csv")
  [ "$(head -n 1 "$work/cli/timeseries.csv" | cut -d, -f1,2,5,10)" = "t,volume,gauge,cz" ] || fail "timeseries columns changed"
  ref_t=$(echo "$row" | cut -d, -f1) ref_volume=$(echo "$row" | cut -d, -f2)
  ref_gauge=$(echo "$row" | cut -d, -f5) ref_cz=$(echo "$row" | cut -d, -f10)
}

# Compares a consumer's listing with the command's (both printed with %.9g of the same doubles).
compare() {
  local out=$1
  [ "$(value "$out" version)" = "0.2.0" ] || fail "version $(value "$out" version)"
  [ "$(value "$out" vertices)" = 162 ] || fail "vertices $(value "$out" vertices), expected 162"
  [ "$(value "$out" steps)" = 200 ] || fail "steps $(value "$out" steps), expected 200"
  for k in t volume gauge cz; do
    local want="ref_$k"
    [ "$(value "$out" $k)" = "${!want}" ] || fail "$k: consumer $(value "$out" $k), balloon simulate ${!want}"
  done
  echo "$mode: t ${ref_t} s, volume ${ref_volume} m³, gauge ${ref_gauge} Pa, cz ${ref_cz} m: same as balloon simulate"
}

configure() {  # configure SOURCE BUILD [cmake args]: a consumer project against the installed tree
  local s=$1 b=$2
  shift 2
  cmake -S "$s" -B "$b" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" "$@"
}

build_project() {  # build_project SOURCE BUILD [cmake args]: configure and build, logs shown on failure
  local s=$1 b=$2
  shift 2
  mkdir -p "$b"
  configure "$s" "$b" "$@" > "$b.configure.log" 2>&1 || { cat "$b.configure.log"; fail "configure $s"; }
  cmake --build "$b" > "$b.build.log" 2>&1 || { cat "$b.build.log"; fail "build $s"; }
}

[ -d "$prefix" ] || [ "$mode" = install ] || fail "no installed tree at $prefix (the install entry runs first)"
rm -rf "$work"
mkdir -p "$work"
case "$mode" in
  install)
    rm -rf "$prefix"
    cmake --install "$build" --prefix "$prefix" > "$work/install.log"
    for f in bin/balloon include/balloon/balloon.hpp include/balloon/balloon.h include/balloon/version.hpp \
             include/balloon/physics/simulation.hpp lib/libballoon_core.a lib/libballoon_io.a lib/libballoon_c.so \
             lib/cmake/balloon/balloonConfig.cmake lib/cmake/balloon/balloonConfigVersion.cmake \
             lib/cmake/balloon/balloonTargets.cmake lib/pkgconfig/balloon.pc; do
      [ -e "$prefix/$f" ] || fail "$f is not installed"
    done
    # Internal kernels stay out of the public headers, and the public headers need only Eigen
    # and the standard library.
    for f in forces.hpp membrane_pass.hpp simulation_internal.hpp implicit_objective.hpp; do
      [ -z "$(find "$prefix/include" -name "$f")" ] || fail "internal header $f is installed"
    done
    bad=$(grep -rhoE '^#include <[^>]+>' "$prefix/include" | sort -u |
          grep -vE '<(Eigen/[A-Za-z]+|[a-z_]+|stddef\.h|stdint\.h|balloon/[a-z_/]+\.(hpp|h))>' || true)
    [ -z "$bad" ] || fail "public headers include $bad"
    # Each installed header compiles on its own with the installed tree and Eigen alone (so a
    # quoted include of an internal header, or a missing include, fails here).
    (cd "$prefix/include" && find balloon -name '*.hpp' | sort) > "$work/headers.txt"
    # (The grep above keeps CGAL and the other system headers out.)
    xargs -P 2 -I{} sh -c 'printf "#include <%s>\n" "$1" |
        c++ -std=c++17 -fsyntax-only -x c++ -I"$2" -isystem /usr/include/eigen3 - ||
        { echo "$1 does not compile alone" >&2; exit 255; }' _ {} "$prefix/include" \
        < "$work/headers.txt" || fail "a header does not compile on its own"
    for std in c99 c11; do
      printf '#include <balloon/balloon.h>\nint main(void) { return balloon_version() == 0; }\n' |
        cc -std=$std -pedantic -Werror -Wall -Wextra -fsyntax-only -x c -I"$prefix/include" - || fail "balloon.h is not $std"
    done
    # Every public header is in the umbrella header.
    for h in $(cd "$prefix/include" && find balloon -name '*.hpp' ! -name balloon.hpp | sort); do
      grep -q "#include \"$h\"" "$prefix/include/balloon/balloon.hpp" || fail "balloon.hpp does not include $h"
    done
    # The C library exports the C interface and nothing else.
    others=$(nm -D --defined-only "$prefix/lib/libballoon_c.so" | awk '$3 !~ /^balloon_/ && $3 != "" {print $2, $3}')
    [ -z "$others" ] || fail "libballoon_c.so exports $others"
    echo "install: $(find "$prefix" -type f | wc -l) files, $(nm -D --defined-only "$prefix/lib/libballoon_c.so" | awk '$2 == "T"' | wc -l) C functions exported"
    ;;
  cpp)
    scene
    cli_reference
    build_project "$src/examples/cpp" "$work/build"
    "$work/build/rise" "$work/scene.json" 200 > "$work/out.txt"
    compare "$work/out.txt"
    # The version file: 0.2 is found, 0.3 and 0.1 are not (0.x minor versions are not compatible).
    mkdir -p "$work/version"
    for v in 0.3 0.1; do
      printf 'cmake_minimum_required(VERSION 3.22)\nproject(v LANGUAGES CXX)\nfind_package(balloon %s CONFIG REQUIRED)\n' "$v" \
        > "$work/version/CMakeLists.txt"
      if configure "$work/version" "$work/version/b$v" > "$work/version/$v.log" 2>&1; then
        fail "find_package(balloon $v) accepted version 0.2.0"
      fi
      grep -q 'balloonConfig.cmake, version: 0.2.0' "$work/version/$v.log" || fail "find_package(balloon $v) failed for another reason"
    done
    ;;
  c)
    scene
    cli_reference
    build_project "$src/examples/c" "$work/build"
    "$work/build/rise_c" "$work/scene.json" 200 > "$work/out.txt"
    compare "$work/out.txt"
    # A C and C++ project that asks for the C component alone needs none of the C++ dependencies
    # (here assimp is made unfindable); without COMPONENTS it would look for them.
    mkdir -p "$work/component"
    cp "$src/examples/c/rise.c" "$work/component/"
    printf 'cmake_minimum_required(VERSION 3.22)\nproject(component LANGUAGES C CXX)\n%s\nadd_executable(rise_c rise.c)\ntarget_link_libraries(rise_c PRIVATE balloon::balloon_c)\n' \
      'find_package(balloon 0.2 CONFIG REQUIRED ${BALLOON_COMPONENTS})' > "$work/component/CMakeLists.txt"
    # (a configure failure here means COMPONENTS C needed the C++ dependencies)
    build_project "$work/component" "$work/component/b" -DCMAKE_DISABLE_FIND_PACKAGE_assimp=ON "-DBALLOON_COMPONENTS=COMPONENTS;C"
    if configure "$work/component" "$work/component/b2" -DCMAKE_DISABLE_FIND_PACKAGE_assimp=ON > "$work/component/cxx.log" 2>&1; then
      fail "without COMPONENTS a C++ project found balloon with assimp disabled (the check above proves nothing)"
    fi
    # pkg-config for C: balloon_c.pc
    flags=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs balloon_c)
    # shellcheck disable=SC2086
    cc -std=c11 "$src/examples/c/rise.c" -o "$work/rise_pc" $flags -Wl,-rpath,"$prefix/lib"
    "$work/rise_pc" "$work/scene.json" 200 > "$work/out_pc.txt"
    compare "$work/out_pc.txt"
    ;;
  pkgconfig)
    scene
    cli_reference
    flags=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs balloon)
    # shellcheck disable=SC2086
    c++ -std=c++17 -O1 "$src/examples/cpp/rise.cpp" -o "$work/rise" $flags
    "$work/rise" "$work/scene.json" 200 > "$work/out.txt"
    compare "$work/out.txt"
    ;;
  python)
    scene
    cli_reference
    export PYTHONPATH="$prefix/lib/python3/dist-packages"
    /usr/bin/python3 - "$work/scene.json" > "$work/out.txt" <<'PY'
import sys
import balloon
sim = balloon.Simulation(balloon.load_scene(sys.argv[1]))
sim.step(200)
d = sim.diagnostics()
print("version", balloon.__version__)
print("vertices", len(sim.positions))
print("steps", sim.steps)
for k, v in (("t", d["time"]), ("volume", d["volume"]), ("gauge", d["gauge"]), ("cz", d["centroid"][2])):
    print(k, "%.9g" % v)
PY
    grep -q install-test <(/usr/bin/python3 -c 'import balloon; print(balloon.__file__)') || fail "imported balloon from elsewhere"
    compare "$work/out.txt"
    ;;
  readme)
    # snippet LANG: the ```LANG block between <!-- snippet: NAME --> and <!-- /snippet --> in README.md
    snippet() {
      /usr/bin/python3 - "$src/README.md" "$1" "$2" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
block = re.search(r"<!-- snippet: %s -->(.*?)<!-- /snippet -->" % sys.argv[2], text, re.S)
code = re.search(r"```%s\n(.*?)```" % sys.argv[3], block.group(1), re.S)
sys.stdout.write(code.group(1))
PY
    }
    mkdir -p "$work/cpp" "$work/c"
    { printf 'cmake_minimum_required(VERSION 3.22)\nproject(readme LANGUAGES CXX)\nset(CMAKE_CXX_STANDARD 17)\n'
      printf 'add_executable(app main.cpp)\n'; snippet cpp cmake; } > "$work/cpp/CMakeLists.txt"
    snippet cpp cpp > "$work/cpp/main.cpp"
    { printf 'cmake_minimum_required(VERSION 3.22)\nproject(readme LANGUAGES C)\nadd_executable(app main.c)\n'
      printf 'target_link_libraries(app PRIVATE balloon::balloon_c)\nfind_package(balloon 0.2 CONFIG REQUIRED)\n'; } \
      > "$work/c/CMakeLists.txt"
    snippet c c > "$work/c/main.c"
    snippet python python > "$work/snippet.py"
    (cd "$src" && PYTHONPATH="$prefix/lib/python3/dist-packages" /usr/bin/python3 "$work/snippet.py") > "$work/py.txt" ||
      fail "the Python snippet exited $?"
    cat "$work/py.txt"
    grep -qE '^\(642, 3\) t 1\.000 s, volume 0\.[0-9]{5} m\^3' "$work/py.txt" || fail "the Python snippet printed something else"
    for lang in cpp c; do
      build_project "$work/$lang" "$work/$lang/build"
      (cd "$src" && "$work/$lang/build/app") > "$work/$lang/out.txt" || fail "the $lang snippet exited $?"
      cat "$work/$lang/out.txt"
      # 500 steps of the party balloon's 2 ms: t = 1 s, before it pops (3.18 s).
      grep -qE '^t 1\.000 s, volume 0\.[0-9]{5} m\^3' "$work/$lang/out.txt" || fail "the $lang snippet printed something else"
    done
    ;;
  rust)
    bindgen=$(command -v bindgen || true)
    rustc=$(command -v rustc || ls "$HOME"/.cargo/bin/rustc 2>/dev/null || true)
    if [ -z "$bindgen" ] || [ -z "$rustc" ]; then
      echo "SKIPPED: needs bindgen (Debian's bindgen) and rustc; found bindgen='$bindgen' rustc='$rustc'"
      exit 77
    fi
    scene
    cli_reference
    # bindgen-clean: the header binds with no warnings.
    "$bindgen" "$prefix/include/balloon/balloon.h" --allowlist-function 'balloon_.*' --allowlist-type 'balloon_.*' \
      --allowlist-var 'BALLOON_.*' --size_t-is-usize -o "$work/balloon_sys.rs" 2> "$work/bindgen.log" || { cat "$work/bindgen.log"; fail "bindgen"; }
    [ ! -s "$work/bindgen.log" ] || { cat "$work/bindgen.log"; fail "bindgen warned"; }
    grep -q 'pub fn balloon_sim_create_json' "$work/balloon_sys.rs" || fail "no balloon_sim_create_json in the bindings"
    cp "$src/examples/rust/rise.rs" "$work/rise.rs"
    "$rustc" --edition 2021 -O "$work/rise.rs" -o "$work/rise_rs" -L "$prefix/lib" -l balloon_c \
      -C link-arg=-Wl,-rpath,"$prefix/lib" 2> "$work/rustc.log" ||
      { cat "$work/rustc.log"; fail "rustc"; }
    (cd "$work" && ./rise_rs scene.json 200) > "$work/out.txt"
    compare "$work/out.txt"
    ;;
  *) fail "unknown mode" ;;
esac
