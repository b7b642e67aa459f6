#!/usr/bin/env python3
"""Writes the fuzz harnesses' seed corpus (tests/fuzz/corpus/NAME/) from real files: the shared data
(../shared/data), a generated tiny site and the presets. Seeds stay small (a few tens of KB each).

    scripts/fuzz-seeds.py SITE_DIR PROJECT_FILE
SITE_DIR: a small site (`plumbline synth --preset tiny --set corners_per_keyframe=30
--set keyframe_spacing_m=3`), PROJECT_FILE: that site registered (`plumbline register`).
The multi-file inputs are joined at the harnesses' marker line (tests/fuzz/fuzz_input.hpp).
"""
import os
import struct
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, "..", "shared", "data")
MARK = b"\n--plumbline-fuzz-part--\n"


def put(name, seed, data):
    d = os.path.join(ROOT, "tests", "fuzz", "corpus", name)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, seed), "wb") as f:
        f.write(data)


def read(*path):
    with open(os.path.join(*path), "rb") as f:
        return f.read()


def colmap_binary(folder):
    """The COLMAP text model in `folder` in COLMAP's binary layout (colmap/src/base/reconstruction.cc)."""
    models = {"SIMPLE_PINHOLE": (0, 3), "PINHOLE": (1, 4), "SIMPLE_RADIAL": (2, 4), "RADIAL": (3, 5),
              "OPENCV": (4, 8)}
    lines = lambda f: [l for l in read(folder, f).decode().splitlines() if l and not l.startswith("#")]
    cams = lines("cameras.txt")
    out_c = struct.pack("<Q", len(cams))
    for l in cams:
        t = l.split()
        mid, n = models[t[1]]
        out_c += struct.pack("<iiQQ", int(t[0]), mid, int(t[2]), int(t[3]))
        out_c += struct.pack("<" + "d" * n, *map(float, t[4:4 + n]))
    img = lines("images.txt")
    out_i = struct.pack("<Q", len(img) // 2)
    for a, b in zip(img[0::2], img[1::2]):
        t = a.split()
        out_i += struct.pack("<i7di", int(t[0]), *map(float, t[1:8]), int(t[8]))
        out_i += t[9].encode() + b"\0"
        p = b.split()
        out_i += struct.pack("<Q", len(p) // 3)
        for i in range(0, len(p) - 2, 3):
            out_i += struct.pack("<ddq", float(p[i]), float(p[i + 1]), int(p[i + 2]))
    pts = lines("points3D.txt")[:200]
    out_p = struct.pack("<Q", len(pts))
    for l in pts:
        t = l.split()
        out_p += struct.pack("<Q3d3Bd", int(t[0]), *map(float, t[1:4]), *map(int, t[4:7]), float(t[7]))
        track = t[8:]
        out_p += struct.pack("<Q", len(track) // 2)
        for i in range(0, len(track) - 1, 2):
            out_p += struct.pack("<ii", int(track[i]), int(track[i + 1]))
    return out_c + MARK + out_i + MARK + out_p


def main():
    tiny, project = sys.argv[1], sys.argv[2]
    palace = os.path.join(SHARED, "colmap", "palace")
    put("colmap_text", "palace", MARK.join(read(palace, f) for f in
                                           ("cameras.txt", "images.txt", "points3D.txt")))
    put("colmap_binary", "palace", colmap_binary(palace))
    put("cad", "tiny-obj", b"\x03" + read(tiny, "cad", "model.obj"))
    put("cad", "tiny-glb", b"\x01" + read(tiny, "cad", "model.glb"))
    ifc = read(SHARED, "ifc", "duplex.ifc").split(b"\n")
    put("ifc_text", "duplex-head", b"\n".join(ifc[:400]) + b"\nENDSEC;\nEND-ISO-10303-21;\n")
    put("cad", "duplex-head-ifc", b"\x00" + b"\n".join(ifc[:400]) + b"\nENDSEC;\nEND-ISO-10303-21;\n")
    put("site", "tiny", read(tiny, "site.json") + MARK + read(tiny, "ground_truth.json"))
    for preset in ("tiny", "sample", "paper"):
        put("synth_config", preset, read(ROOT, "data", "presets", preset + ".json"))
    put("clicks", "docs-example", b'{"image": "kf_0003.jpg", "cad_points": [[1.0856, 3.3, 0.2], '
        b'[2.9144, 3.3, 0.2], [2.9144, 1.4712, 0.2], [1.0856, 1.4712, 0.2]], "pixels": [[102.4, 88.1], '
        b'[251.0, 90.3], [249.7, 233.5], [101.2, 231.0]]}\n')
    put("map_json", "docs-example", b'{"format": "plumbline-map", "version": 1, "cameras": [{"id":2,'
        b'"width":640,"height":480,"fx":500.0,"fy":500.5,"cx":319.5,"cy":239.5,"k1":-0.1,"k2":0.01,'
        b'"p1":0.0,"p2":0.0,"k3":0.0}], "keyframes": [{"id":4,"image":"a.png","timestamp":12.25,'
        b'"camera":2,"cam_from_world":{"rotation_wxyz":[0.8,0.0,0.6,0.0],"translation":[1.0,2.0,3.0]}}],'
        b' "points": [{"id":9,"position":[0.5,-1.0,4.0],"reference_keyframe":4,"color":[1,2,255],'
        b'"observations":[[4,100.25,200.5]]}]}\n')
    put("project", "small", read(project))
    put("stella", "small-site", read(tiny, "map", "map.msg"))
    ex = os.path.join(SHARED, "bcf", "examples", "2.1-component-selection")
    import zipfile, io
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        for base, _, files in os.walk(ex):
            for f in files:
                p = os.path.join(base, f)
                z.write(p, os.path.relpath(p, ex))
    put("bcf", "component-selection", buf.getvalue())


if __name__ == "__main__":
    main()
