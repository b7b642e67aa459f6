#!/usr/bin/env python3
# Window openings against the truth: each hole of `plumbline texture` JSON (planes[].holes, CAD
# frame) against the nearest as-built window of ground_truth.json, less the frame width (default
# 0.07 m). Usage: window-holes.py TEXTURE.json GROUND_TRUTH.json [FRAME_WIDTH_M]
import json,math,sys
t=json.load(open(sys.argv[1]))
gt=json.load(open(sys.argv[2]))
fw=float(sys.argv[3]) if len(sys.argv)>3 else 0.07
errs=[]
wins=gt['windows']
for p in t['planes']:
  for h in p.get('holes',[]):
    cx=[sum(c[i] for c in h)/4 for i in range(3)]
    best=min(wins,key=lambda w: math.dist(cx,[sum(c[i] for c in w['asbuilt_corners'])/4 for i in range(3)]))
    a=best['asbuilt_corners']
    xs=[c[0] for c in a]; ys=[c[1] for c in a]; zs=[c[2] for c in a]
    hx=[c[0] for c in h]; hy=[c[1] for c in h]; hz=[c[2] for c in h]
    if max(zs)-min(zs) < 1e-6:
      e=[min(hx)-(min(xs)+fw), max(hx)-(max(xs)-fw), min(hy)-(min(ys)+fw), max(hy)-(max(ys)-fw)]
    else:
      e=[min(hz)-(min(zs)+fw), max(hz)-(max(zs)-fw), min(hy)-(min(ys)+fw), max(hy)-(max(ys)-fw)]
    errs+=e
n=len(errs)
print(n//4,'holes; edge errors mm: mean %.2f rms %.2f max %.2f'%(1000*sum(errs)/n,1000*math.sqrt(sum(e*e for e in errs)/n),1000*max(abs(e) for e in errs)))
print(t['windows'])
