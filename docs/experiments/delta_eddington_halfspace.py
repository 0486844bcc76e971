import math
ss_r, sa, eta, g = 1.0, 0.01, 1.3, 0.9
# Fresnel moments approx (Egan-Hilgeman style) for A
def C1(n): return (0.919317 - 3.4793*n + 6.75335*n**2 - 7.80989*n**3 + 4.98554*n**4 - 1.36881*n**5)/2 if n>=1 else 0
def C2(n): return (0.828421 - 2.62051*n + 3.36231*n**2 - 1.95284*n**3 + 0.236494*n**4 + 0.145787*n**5)/3
A = (1+3*C2(eta))/(1-2*C1(eta))
st_r = ss_r+sa; D = 1/(3*st_r); str_ = math.sqrt(sa/D); zb = 2*A*D
def Rd(s, z):  # flux exitance of unit point source at depth z, extrapolated image at -(z+2zb)
  r1 = math.hypot(s, z); zi = z+2*zb; r2 = math.hypot(s, zi)
  return (z*(1+str_*r1)*math.exp(-str_*r1)/r1**3 + zi*(1+str_*r2)*math.exp(-str_*r2)/r2**3)/(4*math.pi)
def beam(s, sig, w):  # ∫ w sig e^{-sig t} Rd(s,t) dt, substitution u = sig t
  n=4000; L=40.0; h=L/n; tot=0
  for i in range(n):
    u=(i+0.5)*h; tot += math.exp(-u)*Rd(s,u/sig)
  return w*tot*h
f = g*g; ss = ss_r/(1-g); sstar = ss*(1-f); sts = sa+sstar; gs = g/(1+g)
print("sigma_t*", sts, "g*", gs, "alb*", sstar/sts)
for s in [0.5,1,1.5,2,2.5,3,4,5,7,9]:
  iso = beam(s, st_r, ss_r/st_r)
  de = beam(s, sts, (1+gs*sts/st_r)*sstar/sts) - gs*sstar/st_r*Rd(s,0.0)
  print(s, round(de/iso,3))
