#!/usr/bin/env bash
# Issue #21's pencil-beam scoreboard with the new options: each exact-sphere combination
# against the Monte Carlo (the same seed, so the same photons, for every combination) on
# rings from one transport length 1/sigma_t' out, where the simulation's relative standard
# error is below 5 %. Media: the paper's, Skin1 red, Marble red; g = 0, 0.8, 0.9 (sigma_s'
# kept); R0 = 5, 10, 20 mm.
#   bench/anisotropy_scoreboard.sh [BINARY] [PHOTONS] [README]
# Prints a markdown table: case, then mean / worst |model/MC - 1| in percent per model and
# the model of the lowest mean (per row, and over all cases on the last row); with
# README, also writes it between that file's <!-- anisotropy-scoreboard:begin/end --> markers.
# LIGHT=directional: the distant light instead, rings of 4° every 5° of gamma up to 120°
# (the goal's range), the combinations without single scattering (not computed under the
# light yet), markers <!-- anisotropy-scoreboard-lit:begin/end -->.
set -euo pipefail
bin=${1:-build/bin/sss-explorer} photons=${2:-1000000} readme=${3:-}
light=${LIGHT:-pencil}
table() {
models=("--source point" "--source beam --boundary robin" "--source beam --boundary robin --single-scattering"
        "--source beam" "--source beam --exitance flux-fluence --single-scattering"
        "--source point --boundary robin" "--source point --boundary robin --single-scattering")
labels=("point/extrapolated" "beam/robin" "beam/robin+ss" "beam/extrapolated" "beam/extrapolated/ff+ss"
        "point/robin" "point/robin+ss")
if [ "$light" = directional ]; then
  models=("--source point" "--source beam --boundary robin" "--source beam"
          "--source beam --exitance flux-fluence" "--source point --boundary robin")
  labels=("point/extrapolated" "beam/robin" "beam/extrapolated" "beam/extrapolated/ff" "point/robin")
fi
media=("paper 1 0.01 1.3" "Skin1-r 0.74 0.032 1.3" "Marble-r 2.19 0.0021 1.5")
header="| medium | g | R0 (mm) | rings |"; rule="|---|---:|---:|---:|"
for l in "${labels[@]}"; do header+=" $l |"; rule+="---:|"; done
header+=" lowest mean |"; rule+="---|"
echo "$header"; echo "$rule"
declare -A total_mean total_worst; cases=0
for m in "${media[@]}"; do
  read -r name ss sa eta <<<"$m"
  start=$(awk -v s="$ss" -v a="$sa" 'BEGIN {print 1 / (s + a)}')
  for g in 0 0.8 0.9; do
    for r in 5 10 20; do
      row="| $name | $g | $r |"; rings=""; win=""; win_mean=1e9
      for i in "${!models[@]}"; do
        if [ "$light" = directional ]; then
          rings_opts=(--light directional --angles "$(seq -s, 0 5 120)" --ring-width 4); from=0
        else
          rings_opts=(--samples 60 --max-distance 15); from=$start
        fi
        read -r mean worst n < <("$bin" mc --sigma-s "$ss" --sigma-a "$sa" --eta "$eta" --radius "$r" --g "$g" \
            --photons "$photons" "${rings_opts[@]}" ${models[$i]} |
          awk -F, -v s0="$from" '!/^#/ && NR > 1 && $1 >= s0 && $2 > 0 && $3 / $2 < 0.05 {
              q = $6 / $2; d = q > 1 ? q - 1 : 1 - q; sum += d; n++; if (d > w) w = d }
            END { printf "%.1f %.1f %d\n", 100 * sum / n, 100 * w, n }')
        rings=$n; row+=" $mean / $worst |"
        if awk -v a="$mean" -v b="$win_mean" 'BEGIN {exit !(a < b)}'; then win=${labels[$i]} win_mean=$mean; fi
        total_mean[$i]=$(awk -v a="${total_mean[$i]:-0}" -v b="$mean" 'BEGIN {print a + b}')
        total_worst[$i]=$(awk -v a="${total_worst[$i]:-0}" -v b="$worst" 'BEGIN {print (b > a) ? b : a}')
      done
      cases=$((cases + 1))
      echo "${row/| $r |/| $r | $rings |} $win |"
    done
  done
done
row="| **all $cases cases** | | | |"; win=""; win_mean=1e9
for i in "${!models[@]}"; do
  mean=$(awk -v a="${total_mean[$i]}" -v n=$cases 'BEGIN {printf "%.1f", a / n}')
  row+=" **$mean / ${total_worst[$i]}** |"
  if awk -v a="$mean" -v b="$win_mean" 'BEGIN {exit !(a < b)}'; then win=${labels[$i]} win_mean=$mean; fi
done
echo "$row **$win** |"
}
out=$(table)
echo "$out"
if [ -n "$readme" ]; then
  if [ "$light" = directional ]; then
    marker=anisotropy-scoreboard-lit
    body="Under the distant light. Each cell: mean / worst |model/MC − 1| in percent over the rings of γ (4° wide every 5°, 0–120°, where the simulation's relative standard error is below 5 %), $photons photons per case, the same photons for every model. Regenerate with \`LIGHT=directional bench/anisotropy_scoreboard.sh build/bin/sss-explorer $photons README.md\`.

$out"
  else
    marker=anisotropy-scoreboard
    body="Under the pencil beam. Each cell: mean / worst |model/MC − 1| in percent over the rings (0.25 mm wide, from s = 1/σt' to 15 mm, where the simulation's relative standard error is below 5 %), $photons photons per case, the same photons for every model. Regenerate with \`bench/anisotropy_scoreboard.sh build/bin/sss-explorer $photons README.md\`.

$out"
  fi
  BODY="$body" MARKER="$marker" python3 - "$readme" <<'PY'
import os, sys
path = sys.argv[1]
text = open(path).read()
begin, end = "<!-- %s:begin -->" % os.environ["MARKER"], "<!-- %s:end -->" % os.environ["MARKER"]
i, j = text.index(begin) + len(begin), text.index(end)
open(path, "w").write(text[:i] + "\n" + os.environ["BODY"] + "\n" + text[j:])
PY
fi
