#!/usr/bin/env python3
"""Footprint weights that reproduce the paper's Table 6 (issue 12), from a simulated survey's visits.

For every region and band: the flux-mean single-visit depth m5 of the survey (non-DD) visits, the visits a
point needs to reach the paper's co-added depth median D (Modified Feature-Based, Table 6),
10^(0.8 (D - m5)), and that number relative to WFD r: the footprint weight. Regions follow config/defaults.yaml
(SCP dec < -62; GP |b| < 10 and dec < 10; WFD dec < 2; NES |beta| < 10). Run by hand, not in CI:

    build/fbsched simulate --out year.db && tools/table6_weights.py year.db
"""
import math
import sqlite3
import sys

db=sys.argv[1]
con=sqlite3.connect(db)
rows=con.execute("select fieldRA, fieldDec, band, fiveSigmaDepth, airmass from observations where science_program!='DD'").fetchall()
# ICRS -> galactic rotation matrix (Hipparcos)
M=[[-0.0548755604,-0.8734370902,-0.4838350155],[0.4941094279,-0.4448296300,0.7469822445],[-0.8676661490,-0.1980763734,0.4559837762]]
eps=math.radians(23.4393)
def region(ra,dec):
    r=math.radians(ra); d=math.radians(dec)
    x,y,z=math.cos(d)*math.cos(r),math.cos(d)*math.sin(r),math.sin(d)
    gz=M[2][0]*x+M[2][1]*y+M[2][2]*z; b=math.degrees(math.asin(gz))
    ez=-math.sin(eps)*y+math.cos(eps)*z; beta=math.degrees(math.asin(ez))
    if dec<-62: return 'SCP'
    if abs(b)<10 and dec<10: return 'GP'
    if dec<2: return 'WFD'
    if abs(beta)<10: return 'NES'
    return None
acc={}
for ra,dec,b,m5,X in rows:
    R=region(ra,dec)
    if R is None: continue
    a=acc.setdefault((R,b),[0,0.0,0.0]); a[0]+=1; a[1]+=10**(0.8*m5); a[2]+=X
paper={'WFD':dict(u=25.68,g=27.18,r=27.14,i=26.56,z=25.87,y=24.92),'GP':dict(u=25.32,g=26.69,r=26.21,i=25.68,z=25.03,y=24.01),
'SCP':dict(u=25.10,g=26.56,r=26.08,i=25.43,z=24.81,y=23.88),'NES':dict(g=26.47,r=26.43,i=25.88,z=25.16)}
m5={}
for (R,b),(n,f,X) in sorted(acc.items()):
    m5[(R,b)]=1.25*math.log10(f/n); print(R,b,n,'m5eff %.2f X %.3f'%(m5[(R,b)],X/n))
# visits needed per point for paper depth
print('needed visits per point for the paper depth, and weight rel. WFD r')
need={}
for R in paper:
  for b,D in paper[R].items():
    if (R,b) in m5: need[(R,b)]=10**(0.8*(D-m5[(R,b)]))
ref=need[('WFD','r')]
for R in paper:
  print(R,' '.join('%s %.0f (%.3f)'%(b,need[(R,b)],need[(R,b)]/ref) for b in 'ugrizy' if (R,b) in need))
