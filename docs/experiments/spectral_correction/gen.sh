#!/usr/bin/env bash
# training set: sigma_t' = 1, albedo a, g, R, eta
bin=${BIN:-build/bin/sss-explorer}
out=${DATA:-/tmp/fit/data}
for eta in 1.3 1.5; do for a in 0.9 0.95 0.98 0.995; do for g in 0 0.8 0.9; do for R in 5 10 20; do
  ss=$a; sa=$(awk -v a=$a 'BEGIN{print 1-a}')
  tag="a${a}_g${g}_R${R}_e${eta}"
  [ -s $out/$tag.lit ] && continue
  $bin mc --sigma-s $ss --sigma-a $sa --eta $eta --radius $R --g $g --photons 500000 --samples 60 --max-distance 15 --source beam --boundary robin > $out/$tag.pen
  $bin mc --sigma-s $ss --sigma-a $sa --eta $eta --radius $R --g $g --photons 500000 --light directional --angles $(seq -s, 0 5 120) --ring-width 4 --source beam --boundary robin > $out/$tag.lit
  M=$(awk -v R=$R 'BEGIN{print int(14*R)+100}')
  ${DUMP:-/tmp/fit/dump} $ss $sa $eta $R $M > $out/$tag.coef
done; done; done; done
echo done
