import os, sys; sys.path.insert(0, os.path.dirname(os.path.abspath(__file__))); from fit import *
import math
fs=[lambda k: 1.0, lambda k: math.exp(-k/0.15), lambda k: math.exp(-k/0.5), lambda k: math.exp(-k/1.5), lambda k: math.exp(-k/0.05)]
for tag in sys.argv[1:]:
  R=float(re.search(r'_R(\d+)',tag).group(1))
  kap, pts = load(tag, R); rows=design(kap, pts, fs)
  for wl in [1, 3, 10]:
    rr=[r for r in rows if r[0]=='p'] + [r for r in rows if r[0]=='l']*wl
    c=lsq(rr); s=score(rows,c)
    print(tag, wl, ' '.join('%.3f'%x for x in c), ' pen %.1f/%.1f -> %.1f/%.1f' % s['p'], ' lit %.1f/%.1f -> %.1f/%.1f' % s['l'])
