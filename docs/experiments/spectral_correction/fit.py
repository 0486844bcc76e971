import math, glob, os, sys, re
import os
DATA = os.environ.get("DATA", "/tmp/fit/data")
def leg_all(x, M):
  P=[1.0, x]
  for m in range(2,M): P.append(((2*m-1)*x*P[-1]-(m-1)*P[-2])/m)
  return P[:M]
def read_mc(path, start):
  rows=[]
  for l in open(path):
    if l.startswith('#') or l[0].isalpha(): continue
    v=[float(t) for t in l.split(',')]
    if v[1] > 0 and v[2]/v[1] < 0.05 and v[0] >= start: rows.append(v)
  return rows
def load(tag, R, st=1.0):
  coef=[l.split() for l in open(f'{DATA}/{tag}.coef')]
  a=[float(c[1]) for c in coef]; d=[float(c[2]) for c in coef]
  M=len(a); kap=[(m+0.5)/(R*st) for m in range(M)]
  pts=[]
  for v in read_mc(f'{DATA}/{tag}.pen', 1/st):
    P=leg_all(math.cos(v[0]/R), M); pts.append(('p', v[1], v[5], [a[m]*P[m] for m in range(M)]))
  for v in read_mc(f'{DATA}/{tag}.lit', 0):
    P=leg_all(math.cos(math.radians(v[0])), M); pts.append(('l', v[1], v[5], [d[m]*P[m] for m in range(M)]))
  return kap, pts
def basis(kap, which):
  return [[f(k) for k in kap] for f in which]
def solve(A, b):
  n=len(b); A=[r[:]+[b[i]] for i,r in enumerate(A)]
  for i in range(n):
    p=max(range(i,n), key=lambda r: abs(A[r][i])); A[i],A[p]=A[p],A[i]
    for r in range(n):
      if r!=i:
        f=A[r][i]/A[i][i]
        for c in range(i,n+1): A[r][c]-=f*A[i][c]
  return [A[i][n]/A[i][i] for i in range(n)]
def design(kap, pts, fs):
  B=basis(kap, fs); rows=[]
  for kind, mc, model, terms in pts:
    rows.append((kind, mc, model, [sum(Bj[m]*terms[m] for m in range(len(terms)))/mc for Bj in B]))
  return rows
def lsq(rows, lam=1e-6):
  n=len(rows[0][3]); ATA=[[0]*n for _ in range(n)]; ATb=[0]*n
  for kind, mc, model, x in rows:
    r = 1 - model/mc
    for i in range(n):
      ATb[i]+=x[i]*r
      for j in range(n): ATA[i][j]+=x[i]*x[j]
  for i in range(n): ATA[i][i]+=lam
  return solve(ATA, ATb)
def score(rows, c):
  out={}
  for kind in 'pl':
    e=[abs((model/mc + sum(ci*xi for ci,xi in zip(c,x))) - 1) for k,mc,model,x in rows if k==kind]
    e0=[abs(model/mc-1) for k,mc,model,x in rows if k==kind]
    out[kind]=(100*sum(e0)/len(e0), 100*max(e0), 100*sum(e)/len(e), 100*max(e))
  return out
