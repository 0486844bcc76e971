#!/usr/bin/env bash
# Issue #23: which curvature rule transfers from the sphere to an ellipsoid. Photon transport
# in ellipsoids (`mc --shape ellipsoid:A,B,C`, the pencil beam at the pole (0, 0, C)) against
# the best sphere model (beam/robin) used three ways: on the half-space (planar), on the
# sphere of the mean curvature, on the sphere of the normal curvature along each sector's
# direction (directional). Rings of section arc length 0.5 mm wide from one transport length
# 1/sigma_t' to 12 mm (or the shortest half section), in the sectors 0, 45, 90 deg +- 15 deg,
# where the simulation's relative standard error is below 5 %.
#   bench/ellipsoid_scoreboard.sh [BINARY] [PHOTONS] [README]
# Prints a markdown table (mean / worst |rule/MC - 1| in percent over the rings of all three
# sectors; under the pencil also the first-order rule (c), the paper's model's first-order
# curvature correction on the planar column); with README, writes it between <!-- ellipsoid-scoreboard:begin/end -->.
# LIGHT=directional: the distant light from +z instead, rings of gamma 4 deg wide every 5 deg
# to 120 deg in the two principal sections, the rules lit at each ring's point's curvature;
# markers <!-- ellipsoid-scoreboard-lit:begin/end -->.
set -euo pipefail
bin=${1:-build/bin/sss-explorer} photons=${2:-1000000} readme=${3:-}
light=${LIGHT:-pencil}
nrules=4
[ "$light" = directional ] && nrules=3
lit_row() {  # mean/worst per rule over both sections' rings
  "$bin" mc --sigma-s "$ss" --sigma-a "$sa" --eta "$eta" --photons "$photons" \
      --shape "ellipsoid:$shape" --light directional --angles "$(seq -s, 0 5 120)" --ring-width 4 \
      --source beam --boundary robin |
    awk -F, '
      /^#/ { next }
      !head { for (i = 1; i <= NF; i++) col[$i] = i; head = 1; next }
      {
        split("0 90", phis, " ")
        for (p = 1; p <= 2; p++) {
          m = $(col["mc_" phis[p]]); e = $(col["mc_stderr_" phis[p]])
          if (!(m > 0) || e / m >= 0.05) continue
          n++
          v[1] = $(col["planar"]); v[2] = $(col["mean_" phis[p]]); v[3] = $(col["directional_" phis[p]])
          for (k = 1; k <= 3; k++) { q = v[k] / m; d = q > 1 ? q - 1 : 1 - q; s[k] += d; if (d > w[k]) w[k] = d }
        }
      }
      END { printf "%d", n; for (k = 1; k <= 3; k++) printf " %.1f %.1f", 100 * s[k] / n, 100 * w[k] }'
}
table() {
if [ "$light" = directional ]; then
  echo "| shape A,B,C (mm) | kappa1, kappa2 (1/mm) | medium | rings | planar | mean curvature | directional |"
  echo "|---|---|---|---:|---:|---:|---:|"
else
  echo "| shape A,B,C (mm) | kappa1, kappa2 (1/mm) | medium | rings | planar | mean curvature | directional | first order |"
  echo "|---|---|---|---:|---:|---:|---:|---:|"
fi
declare -A sum worst; cases=0
media=("paper 1 0.01 1.3" "Skin1-r 0.74 0.032 1.3" "Marble-r 2.19 0.0021 1.5")
for shape in 10,10,10 20,10,10 30,10,10 30,20,10 15,5,5 60,20,20; do
  IFS=, read -r A B C <<<"$shape"
  k=$(awk -v a="$A" -v b="$B" -v c="$C" 'BEGIN { printf "%.3g, %.3g", c / (a * a), c / (b * b) }')
  for m in "${media[@]}"; do
    read -r name ss sa eta <<<"$m"
    start=$(awk -v s="$ss" -v a="$sa" 'BEGIN {print 1 / (s + a)}')
    max=$(awk -v c="$C" 'BEGIN { m = 3.14159 * c * 0.9; print (m < 12 ? m : 12) }')
    n=$(awk -v m="$max" 'BEGIN { print int(m / 0.5) }')
    if [ "$light" = directional ]; then row=$(lit_row); else
    row=$("$bin" mc --sigma-s "$ss" --sigma-a "$sa" --eta "$eta" --photons "$photons" \
        --shape "ellipsoid:$shape" --samples "$n" --max-distance "$(awk -v n="$n" 'BEGIN {print n * 0.5}')" \
        --source beam --boundary robin |
      awk -F, -v s0="$start" '
        /^#/ { next }
        !head { for (i = 1; i <= NF; i++) col[$i] = i; head = 1; next }
        $1 >= s0 {
          split("0 45 90", phis, " ")
          for (p = 1; p <= 3; p++) {
            m = $(col["mc_" phis[p]]); e = $(col["mc_stderr_" phis[p]])
            if (!(m > 0) || e / m >= 0.05) continue
            n++
            v[1] = $(col["planar"]); v[2] = $(col["mean"]); v[3] = $(col["directional_" phis[p]])
            v[4] = $(col["first_order_" phis[p]])
            for (k = 1; k <= 4; k++) { q = v[k] / m; d = q > 1 ? q - 1 : 1 - q; s[k] += d; if (d > w[k]) w[k] = d }
          }
        }
        END { printf "%d", n; for (k = 1; k <= 4; k++) printf " %.1f %.1f", 100 * s[k] / n, 100 * w[k] }')
    fi
    read -r rings e1 w1 e2 w2 e3 w3 e4 w4 <<<"$row"
    line="| $shape | $k | $name | $rings | $e1 / $w1 | $e2 / $w2 | $e3 / $w3 |"
    [ "$light" = directional ] || line+=" $e4 / $w4 |"
    echo "$line"
    cases=$((cases + 1))
    for j in $(seq 1 "$nrules"); do
      eval "e=\$e$j w=\$w$j"
      sum[$j]=$(awk -v a="${sum[$j]:-0}" -v b="$e" 'BEGIN {print a + b}')
      worst[$j]=$(awk -v a="${worst[$j]:-0}" -v b="$w" 'BEGIN {print (b > a) ? b : a}')
    done
  done
done
row="| **all $cases cases** | | | |"
for j in $(seq 1 "$nrules"); do
  row+=" **$(awk -v a="${sum[$j]}" -v n=$cases 'BEGIN {printf "%.1f", a / n}') / ${worst[$j]}** |"
done
echo "$row"
}
out=$(table)
echo "$out"
if [ -n "$readme" ]; then
  marker=ellipsoid-scoreboard
  [ "$light" = directional ] && marker=ellipsoid-scoreboard-lit
  what="Under the pencil beam at the pole. Each cell: mean / worst |rule/MC − 1| in percent over the rings (0.5 mm of section arc length, from s = 1/σt', sectors 0°, 45°, 90° ± 15°, where the simulation's relative standard error is below 5 %)"
  [ "$light" = directional ] && what="Under the distant light from +z. Each cell: mean / worst |rule/MC − 1| in percent over the rings of γ (4° wide every 5° to 120°, in the principal sections along x and y, normal azimuth ± 15°, where the simulation's relative standard error is below 5 %; the rules lit at each ring's centre on the sphere of the curvature at its point)"
  BODY="$what, $photons photons per case, the rules from the best sphere model (beam/robin). Regenerate with \`${LIGHT:+LIGHT=$LIGHT }bench/ellipsoid_scoreboard.sh build/bin/sss-explorer $photons README.md\`.

$out" MARKER="$marker" python3 - "$readme" <<'PY'
import os, sys
path = sys.argv[1]; text = open(path).read()
begin, end = "<!-- %s:begin -->" % os.environ["MARKER"], "<!-- %s:end -->" % os.environ["MARKER"]
if begin not in text:
    sys.exit(f"{path}: no {begin} marker")
head, rest = text.split(begin, 1); _, tail = rest.split(end, 1)
open(path, "w").write(head + begin + "\n" + os.environ["BODY"] + "\n" + end + tail)
PY
fi
