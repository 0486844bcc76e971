#!/usr/bin/env bash
# Issue #22: each model under environments against photon transport (`mc --light
# environment`), patch by patch: RH01's three environments and a sun over a sky; the
# paper's medium, Skin1 red and Marble red (the environments' red channel); R0 = 5, 10,
# 20 mm; 16 x 8 patches of normals, those where the simulation's relative standard error is
# below 5 %. Columns: the paper's exact model, the best model (beam/robin), the paper's
# dipole, `local` (the flat surface, Lambert with Fresnel) and wrap shading.
#   bench/environment_scoreboard.sh [BINARY] [PHOTONS] [README]
# Prints a markdown table (mean / worst |model/MC - 1| in percent); with README, writes it
# between <!-- environment-scoreboard:begin/end -->.
set -euo pipefail
bin=${1:-build/bin/sss-explorer} photons=${2:-1000000} readme=${3:-}
table() {
echo "| environment | medium | R0 (mm) | patches | paper exact | best (beam/robin) | dipole | local | wrap |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|"
declare -A sum worst; cases=0
media=("paper 1 0.01 1.3" "Skin1-r 0.74 0.032 1.3" "Marble-r 2.19 0.0021 1.5")
for env in rh01:grace rh01:eucalyptus rh01:stpeters sky:40,30; do
  for m in "${media[@]}"; do
    read -r name ss sa eta <<<"$m"
    for r in 5 10 20; do
      row=$("$bin" mc --sigma-s "$ss" --sigma-a "$sa" --eta "$eta" --radius "$r" --photons "$photons" \
          --light environment --env "$env" --width 16 --height 8 --source beam --boundary robin |
        awk -F, '!/^#/ && NR > 1 && $3 > 0 && $4 / $3 < 0.05 {
            n++; split("5 9 6 7 8", col, " ")
            for (k = 1; k <= 5; k++) { q = $(col[k]) / $3; d = q > 1 ? q - 1 : 1 - q; s[k] += d; if (d > w[k]) w[k] = d } }
          END { printf "%d", n; for (k = 1; k <= 5; k++) printf " %.1f %.1f", 100 * s[k] / n, 100 * w[k] }')
      read -r n e1 w1 e2 w2 e3 w3 e4 w4 e5 w5 <<<"$row"
      echo "| $env | $name | $r | $n | $e1 / $w1 | $e2 / $w2 | $e3 / $w3 | $e4 / $w4 | $e5 / $w5 |"
      cases=$((cases + 1))
      for k in 1 2 3 4 5; do
        eval "e=\$e$k w=\$w$k"
        sum[$k]=$(awk -v a="${sum[$k]:-0}" -v b="$e" 'BEGIN {print a + b}')
        worst[$k]=$(awk -v a="${worst[$k]:-0}" -v b="$w" 'BEGIN {print (b > a) ? b : a}')
      done
    done
  done
done
row="| **all $cases cases** | | | |"
for k in 1 2 3 4 5; do
  row+=" **$(awk -v a="${sum[$k]}" -v n=$cases 'BEGIN {printf "%.1f", a / n}') / ${worst[$k]}** |"
done
echo "$row"
}
out=$(table)
echo "$out"
if [ -n "$readme" ]; then
  BODY="Each cell: mean / worst |model/MC − 1| in percent over the patches of normals (16 × 8, where the simulation's relative standard error is below 5 %), $photons photons per case, the environments' red channel; the diffusion columns averaged over each patch. Regenerate with \`bench/environment_scoreboard.sh build/bin/sss-explorer $photons README.md\`.

$out" python3 - "$readme" <<'PY'
import os, sys
path = sys.argv[1]; text = open(path).read()
begin, end = "<!-- environment-scoreboard:begin -->", "<!-- environment-scoreboard:end -->"
if begin not in text:
    sys.exit(f"{path}: no {begin} marker")
head, rest = text.split(begin, 1); _, tail = rest.split(end, 1)
open(path, "w").write(head + begin + "\n" + os.environ["BODY"] + "\n" + end + tail)
PY
fi
