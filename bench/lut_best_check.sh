#!/usr/bin/env bash
# Issue #21 item 4: the pre-integrated table of the best model (`lut --model best`,
# beam/robin) and of the paper's (`--model exact`) against photon transport under the
# distant light (`mc --light directional`) at the table's three rows, Skin1 r, g, b.
#   bench/lut_best_check.sh [BINARY] [PHOTONS] [README]
# Rows: --min-radius 5 --max-radius 40 --height 3 (R0 = 18.5, 8.9, 5.9 mm); columns
# N.L = -1 + (2i + 1)/24; compared where gamma <= 120 degrees (the issue's range) and the
# simulation's relative standard error is below 5 %, in rings 4 degrees wide. Prints a
# markdown table; with README, writes it between <!-- lut-best-check:begin/end -->.
set -euo pipefail
bin=${1:-build/bin/sss-explorer} photons=${2:-1000000} readme=${3:-}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for model in best exact; do
  "$bin" lut --material Skin1 --model "$model" --width 24 --height 3 --min-radius 5 \
    --max-radius 40 --out "$tmp/$model.csv" 2>/dev/null
done
table() {
echo "| R0 (mm) | channel | angles | best (beam/robin): mean / worst | paper (point/extrapolated): mean / worst |"
echo "|---:|---|---:|---:|---:|"
for radius in $(grep -v '^#' "$tmp/best.csv" | awk -F, 'NR > 1 {print $2}' | uniq); do
  # gamma increasing (mc's order): the columns from N.L = 1 down.
  angles=$(grep -v '^#' "$tmp/best.csv" | awk -F, -v r="$radius" 'NR > 1 && $2 == r && $1 >= -0.5' |
    tac | awk -F, '{ printf "%s%.10g", (n++ ? "," : ""), atan2(sqrt(1 - $1 * $1), $1) * 45 / atan2(1, 1) }')
  for c in 0 1 2; do
    ch=$(echo r g b | cut -d' ' -f$((c + 1)))
    read -r ss sa < <(awk -v c=$c 'BEGIN { split("0.74 0.88 1.01", s); split("0.032 0.17 0.48", a);
                                          print s[c + 1], a[c + 1] }')
    "$bin" mc --sigma-s "$ss" --sigma-a "$sa" --eta 1.3 --radius "$radius" --photons "$photons" \
      --light directional --angles "$angles" --ring-width 4 | grep -v '^#' > "$tmp/mc.csv"
    cells=""
    for model in best exact; do
      cells+=" $({ echo lut; grep -v '^#' "$tmp/$model.csv" | awk -F, -v r="$radius" -v col=$((c + 3)) \
        'NR > 1 && $2 == r && $1 >= -0.5 {print $col}' | tac; } |
        paste -d, "$tmp/mc.csv" - | awk -F, 'NR > 1 && $2 > 0 && $3 / $2 < 0.05 {
          q = $NF / $2; d = q > 1 ? q - 1 : 1 - q; s += d; n++; if (d > w) w = d }
          END { printf "%.1f / %.1f %d", 100 * s / n, 100 * w, n }')"
    done
    read -r bm _ bw bn pm _ pw _ <<<"$cells"
    printf '| %.3g | %s | %d | %s / %s | %s / %s |\n' "$radius" "$ch" "$bn" "$bm" "$bw" "$pm" "$pw"
  done
done
}
out=$(table)
echo "$out"
if [ -n "$readme" ]; then
  BODY="Skin1 under the distant light, \`lut --model best\` and \`lut --model exact\` (the paper's) against \`mc --light directional\` ($photons photons) at the table's rows, rings 4° wide at the columns' γ ≤ 120° where the simulation's relative standard error is below 5 %; |lut/MC − 1| in percent. Regenerate with \`bench/lut_best_check.sh build/bin/sss-explorer $photons README.md\`.

$out" python3 - "$readme" <<'PY'
import os, sys
path = sys.argv[1]; text = open(path).read()
begin, end = "<!-- lut-best-check:begin -->", "<!-- lut-best-check:end -->"
if begin not in text:
    sys.exit(f"{path}: no {begin} marker")
head, rest = text.split(begin, 1); _, tail = rest.split(end, 1)
open(path, "w").write(head + begin + "\n" + os.environ["BODY"] + "\n" + end + tail)
PY
fi
