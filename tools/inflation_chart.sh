#!/usr/bin/env bash
# The inflation chart of docs/cli.md (docs/figures/inflation_curves.png): `balloon equilibrium
# --sweep-fill` on the three scenes/*_inflation.json (icosphere level 4, R0 0.15 m, H0 0.2 mm:
# neo-Hookean mu 400 kPa, Mooney-Rivlin c2/c1 = 0.1 with the same small-strain mu = 2 (c1 + c2),
# and the latex preset, Gent mu 401.2 kPa, Jm 172.7), gauge pressure against stretch, with the
# thin-sphere laws written out below (not taken from the program) drawn over the points.
# Each material is swept in four pieces at fixed moles (lambda ~1.02..1.5..2.5..4..7), because a
# fill that is linear in overpressure puts most points at large stretch (lambda^3 grows with it).
# Usage: tools/inflation_chart.sh [BALLOON] [OUT.png]   (about a minute on 2 cores)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
balloon="${1:-$root/build/balloon}"
out="${2:-$root/docs/figures/inflation_curves.png}"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
ambient=101325

# The laws, Pa, at R0 = 0.15 m, H0 = 2e-4 m (issue 13 / SPEC.md):
#   neo-Hookean   (2 mu H0 / R0)(1/l - l^-7)
#   Mooney-Rivlin (4 c1 H0 / R0)(1/l - l^-7)(1 + (c2/c1) l^2)
#   Gent          neo-Hookean / (1 - (2 l^2 + l^-4 - 3) / Jm)
laws='
function nh(l, mu) { return 2 * mu * 2e-4 / 0.15 * (1 / l - l ^ -7) }
function mr(l, c1, c2) { return 4 * c1 * 2e-4 / 0.15 * (1 / l - l ^ -7) * (1 + c2 / c1 * l * l) }
function gent(l, mu, jm) { return nh(l, mu) / (1 - (2 * l * l + l ^ -4 - 3) / jm) }
function gauge(m, l) { return m == "neo_hookean" ? nh(l, 4e5) : m == "mooney_rivlin" ? mr(l, 181818.18, 18181.82) : gent(l, 401.2e3, 172.7) }'
# The overpressure fill that holds stretch l at fixed moles: (ambient + gauge) l^3 V0 = (ambient + fill) V0.
fill() { awk -v m="$1" -v l="$2" -v a=$ambient "$laws"' BEGIN { printf "%.6g", (a + gauge(m, l)) * l ^ 3 - a }'; }

for m in neo_hookean mooney_rivlin latex; do
  scene="$root/scenes/${m}_inflation.json"
  : >"$work/$m.csv"
  piece=0
  for range in 1.02:1.5:9 1.5:2.5:8 2.5:4:6 4:7:6; do
    IFS=: read -r from to n <<<"$range"
    piece=$((piece + 1))
    "$balloon" equilibrium "$scene" --out "$work/$m-$piece" --sweep-fill "$(fill $m "$from"):$(fill $m "$to"):$n" >"$work/$m-$piece.log"
    # one CSV per material: the header once, a piece's first row (the last of the one before) once
    if [ $piece -eq 1 ]; then cat "$work/$m-$piece/curve.csv"; else tail -n +3 "$work/$m-$piece/curve.csv"; fi >>"$work/$m.csv"
  done
  awk -F, -v m=$m "$laws"' NR > 1 && $7 == "true" { e = $5 / gauge(m, $4) - 1; if (e < 0) e = -e; if (e > w) { w = e; at = $4 } }
    END { printf "%-14s %d points, largest deviation from the law %.3f%% (at stretch %.3f)\n", m, NR - 1, 100 * w, at }' "$work/$m.csv"
done

cat >"$work/chart.gp" <<GP
set terminal pngcairo size 1000,620 font 'sans,10' noenhanced
set output '$work/chart.png'
set datafile separator ','
set grid
set key top center maxcols 2 font ',9'
set title "Inflation of a sphere, R0 0.15 m, H0 0.2 mm, at fixed moles\\nballoon equilibrium --sweep-fill on icosphere level 4 (points) against the thin-sphere laws (lines)"
set xlabel 'stretch lambda = (V / V_rest)^(1/3)'
set ylabel 'gauge pressure (Pa)'
set xrange [1:7.2]
set yrange [0:1150]
set samples 800
nh(l, mu) = 2 * mu * 2e-4 / 0.15 * (1 / l - l**-7)
mr(l, c1, c2) = 4 * c1 * 2e-4 / 0.15 * (1 / l - l**-7) * (1 + c2 / c1 * l * l)
gent(l, mu, jm) = nh(l, mu) / (1 - (2 * l * l + l**-4 - 3) / jm)
plot nh(x, 4e5) with lines lw 2 lc rgb '#1f77b4' title 'neo-Hookean, mu 400 kPa: law (peak 7^(1/6) = 1.383)', \\
     '$work/neo_hookean.csv' using 4:(strcol(7) eq 'true' ? \$5 : 1/0) skip 1 with points pt 7 ps 1.1 lc rgb '#1f77b4' title 'neo-Hookean: static solver', \\
     mr(x, 181818.18, 18181.82) with lines lw 2 lc rgb '#2ca02c' title 'Mooney-Rivlin, c2/c1 0.1: law (peak 1.476, dip 3.143)', \\
     '$work/mooney_rivlin.csv' using 4:(strcol(7) eq 'true' ? \$5 : 1/0) skip 1 with points pt 5 ps 1.0 lc rgb '#2ca02c' title 'Mooney-Rivlin: static solver', \\
     gent(x, 401.2e3, 172.7) with lines lw 2 lc rgb '#d62728' title 'latex (Gent fit to Treloar, mu 401.2 kPa, Jm 172.7): law', \\
     '$work/latex.csv' using 4:(strcol(7) eq 'true' ? \$5 : 1/0) skip 1 with points pt 9 ps 1.2 lc rgb '#d62728' title 'latex: static solver'
GP
gnuplot "$work/chart.gp"
mkdir -p "$(dirname "$out")"
cp "$work/chart.png" "$out.part" && mv "$out.part" "$out"
echo "wrote $out"
