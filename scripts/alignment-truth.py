#!/usr/bin/env python3
# Usage: scripts/alignment-truth.py PROJECT.plumbline SITE/ground_truth.json TEXTURE_OR_EVAL.json [N]
# Estimated per-keyframe corrections vs the truth: true correction at a facade point = its pixel
# under the true pose minus its pixel under the registered pose (both with distortion). Pure python.
import json, sqlite3, sys, math
proj, gt, res = sys.argv[1], sys.argv[2], sys.argv[3]
c = sqlite3.connect(proj)
fx, fy, cx, cy, k1, k2, p1, p2, k3 = [x or 0 for x in c.execute('select fx,fy,cx,cy,k1,k2,p1,p2,k3 from cameras').fetchone()]
def quat(w, x, y, z):
    return [[1-2*(y*y+z*z), 2*(x*y-w*z), 2*(x*z+w*y)], [2*(x*y+w*z), 1-2*(x*x+z*z), 2*(y*z-w*x)], [2*(x*z-w*y), 2*(y*z+w*x), 1-2*(x*x+y*y)]]
def project(R, t, X):
    q = [sum(R[i][j]*X[j] for j in range(3)) + t[i] for i in range(3)]
    x, y = q[0]/q[2], q[1]/q[2]
    r2 = x*x + y*y
    rad = 1 + k1*r2 + k2*r2*r2 + k3*r2**3
    xd = x*rad + 2*p1*x*y + p2*(r2 + 2*x*x)
    yd = y*rad + p1*(r2 + 2*y*y) + 2*p2*x*y
    return (fx*xd + cx, fy*yd + cy)
reg = {}
for row in c.execute('select ordinal, cam_from_cad_qw, cam_from_cad_qx, cam_from_cad_qy, cam_from_cad_qz, cam_from_cad_tx, cam_from_cad_ty, cam_from_cad_tz, id from keyframes'):
    reg[row[0]] = (quat(*row[1:5]), list(row[5:8]), row[8])
g = json.load(open(gt))
true = {i: (quat(*k['cam_from_cad']['rotation_wxyz']), k['cam_from_cad']['translation']) for i, k in enumerate(g['keyframes'])}
pts = {}
for kf, x, y, z in c.execute('select o.keyframe_id, p.cad_x, p.cad_y, p.cad_z from observations o join map_points p on p.id=o.point_id where p.cad_x is not null'):
    pts.setdefault(kf, []).append((x, y, z))
j = json.load(open(res))
if 'methods' in j: j = j['methods'][0]['texture']
est = {v['keyframe']: v for v in j['alignment']['views']}
f = 0.5*(fx+fy)
rows = []
for k in sorted(reg):
    R, t, kid = reg[k]
    v = est.get(k)
    if v is None or len(pts.get(kid, [])) < 10: continue
    es, ds = [], []
    for X in pts[kid][::3]:
        pr = project(R, t, X)
        if not (0 < pr[0] < 2*cx and 0 < pr[1] < 2*cy): continue
        pt = project(*true[k], X)
        es.append((pt[0]-pr[0], pt[1]-pr[1]))
        qx, qy = (pr[0]-cx)/f, (pr[1]-cy)/f
        ds.append((v['dx_px'] + v['scale_px']*qx - v['roll_px']*qy, v['dy_px'] + v['roll_px']*qx + v['scale_px']*qy))
    if len(es) < 5: continue
    me = (sum(e[0] for e in es)/len(es), sum(e[1] for e in es)/len(es))
    md = (sum(d[0] for d in ds)/len(ds), sum(d[1] for d in ds)/len(ds))
    rows.append((k, me, es, md, ds))
def rms(pairs): return math.sqrt(sum(a*a+b*b for a, b in pairs)/max(1, len(pairs)))
allE = [e for r in rows for e in r[2]]
allDE = [(d[0]-e[0], d[1]-e[1]) for r in rows for e, d in zip(r[2], r[4])]
allEc = [(e[0]-r[1][0], e[1]-r[1][1]) for r in rows for e in r[2]]
E = [r[1] for r in rows]; D = [r[3] for r in rows]
mE = (sum(e[0] for e in E)/len(E), sum(e[1] for e in E)/len(E)); mD = (sum(d[0] for d in D)/len(D), sum(d[1] for d in D)/len(D))
print('views %d; mean over views: true (%.3f, %.3f) est (%.3f, %.3f)' % (len(rows), mE[0], mE[1], mD[0], mD[1]))
print('per point: RMS true %.3f px, RMS est-true %.3f px (shift model floor: true minus its per-view mean %.3f)' % (rms(allE), rms(allDE), rms(allEc)))
print('per view (mean over its points): RMS true %.3f, RMS est-true %.3f, same without the common mean %.3f' % (
    rms(E), rms([(d[0]-e[0], d[1]-e[1]) for d, e in zip(D, E)]), rms([(d[0]-mD[0]-e[0]+mE[0], d[1]-mD[1]-e[1]+mE[1]) for d, e in zip(D, E)])))
if len(sys.argv) > 4:
    for r in rows[:int(sys.argv[4])]: print(r[0], 'true (%.2f %.2f) est (%.2f %.2f)' % (r[1][0], r[1][1], r[3][0], r[3][1]))
