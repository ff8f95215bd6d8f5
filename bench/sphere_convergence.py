#!/usr/bin/env python3
"""Error against mesh size: the shared glass-sphere scene with its sphere
tessellated at 320, 1,280, 5,120 and 20,480 faces, flat and smooth (the
sphere's normals at the vertices), rendered by frustra and compared with
Mitsuba's image of the true sphere (bench/true_sphere_ref.py).

    bench/sphere_convergence.py FRUSTRA_RENDER REF_DIR [--levels 2 3 4 5] [--threads 2]
                                [--smooth-only] [-- FRUSTRA_OPTIONS...]

Prints a table: faces, shading, beams, light-pass and total seconds, relative
RMSE and bias against the reference over its mask, and the RMSE with the
reference's own noise taken out in quadrature. Needs numpy and OpenEXR (the
venv bench/vs_mitsuba.sh sets up).
"""
import argparse
import base64
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.environ.get("FRUSTRA_SHARED", os.path.join(HERE, "..", "..", "shared"))
sys.path.insert(0, os.path.join(SHARED, "tools"))
import lsde_io  # noqa: E402


def icosphere(levels):
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    v = [tuple(c / math.sqrt(sum(x * x for x in p)) for c in p) for p in v]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
         (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
         (8, 6, 7), (9, 8, 1)]
    for _ in range(levels):
        mid, out = {}, []
        def m(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                p = [(x + y) / 2 for x, y in zip(v[a], v[b])]
                n = math.sqrt(sum(x * x for x in p))
                v.append(tuple(x / n for x in p))
                mid[key] = len(v) - 1
            return mid[key]
        for a, b, c in f:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            out += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = out
    return v, f


def variant(src, levels, smooth, out):
    """The shared scene with its glass sphere (centre and radius kept) remade."""
    g = json.load(open(src))
    mesh = next(m for m in g["meshes"] if m["name"] == "glass_sphere")
    prim = mesh["primitives"][0]
    pos = g["accessors"][prim["attributes"]["POSITION"]]
    centre = [(a + b) / 2 for a, b in zip(pos["min"], pos["max"])]
    radius = (pos["max"][0] - pos["min"][0]) / 2
    v, f = icosphere(levels)
    pts = [tuple(centre[k] + radius * p[k] for k in range(3)) for p in v]
    blobs = [b"".join(struct.pack("<3f", *p) for p in pts), b"".join(struct.pack("<3I", *t) for t in f)]
    if smooth:
        blobs.append(b"".join(struct.pack("<3f", *p) for p in v))
    def add(blob, count, kind, component, lo=None, hi=None):
        g["buffers"].append({"byteLength": len(blob),
                             "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()})
        g["bufferViews"].append({"buffer": len(g["buffers"]) - 1, "byteLength": len(blob)})
        acc = {"bufferView": len(g["bufferViews"]) - 1, "componentType": component, "count": count, "type": kind}
        if lo is not None:
            acc["min"], acc["max"] = lo, hi
        g["accessors"].append(acc)
        return len(g["accessors"]) - 1
    lo = [min(p[k] for p in pts) for k in range(3)]
    hi = [max(p[k] for p in pts) for k in range(3)]
    prim["attributes"] = {"POSITION": add(blobs[0], len(pts), "VEC3", 5126, lo, hi)}
    prim["indices"] = add(blobs[1], 3 * len(f), "SCALAR", 5125)
    if smooth:
        prim["attributes"]["NORMAL"] = add(blobs[2], len(v), "VEC3", 5126)
    json.dump(g, open(out, "w"))
    return len(f)


def frustra_options(argv):
    """The script's own arguments, and those after `--` (for frustra-render)."""
    if "--" not in argv:
        return argv, []
    i = argv.index("--")
    return argv[:i], argv[i + 1:]


def errors(img, ref, mask, noise):
    """Relative RMSE and bias of img against ref over the mask, and the RMSE
    with the reference's own noise taken out in quadrature."""
    a, b = img[mask].astype(np.float64), ref[mask].astype(np.float64)
    mu = b.mean()
    rmse = float(np.sqrt(((a - b) ** 2).mean()) / mu)
    bias = float((a.mean() - mu) / mu)
    return rmse, bias, math.sqrt(max(0.0, rmse * rmse - noise * noise))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("frustra")
    ap.add_argument("refs")
    ap.add_argument("--levels", type=int, nargs="+", default=[2, 3, 4, 5])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--smooth-only", action="store_true", help="skip the flat meshes")
    own_args, options = frustra_options(sys.argv[1:])  # options e.g. --min-flux 1e-9
    args = ap.parse_args(own_args)
    ref = lsde_io.read_exr(os.path.join(args.refs, "s2_true_sphere.exr"))
    mask = lsde_io.read_png_gray(os.path.join(args.refs, "s2_true_sphere_mask.png")) > 127
    noise = json.load(open(os.path.join(args.refs, "s2_true_sphere.json")))["est_noise_rel_rmse"]
    src = os.path.join(SHARED, "refs", "s2_glass_sphere.gltf")
    print("reference: Mitsuba ptracer of the true sphere, own noise %.4f" % noise)
    print("| faces | shading | beams | light pass s | total s | rel RMSE | own error | rel bias |")
    print("|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for levels in args.levels:
            for smooth in (True,) if args.smooth_only else (False, True):
                gltf = os.path.join(tmp, "s.gltf")
                faces = variant(src, levels, smooth, gltf)
                exr, led = os.path.join(tmp, "s.exr"), os.path.join(tmp, "s.json")
                start = time.monotonic()
                subprocess.run([args.frustra, gltf, "-o", exr, "-q", "-w", "320", "-t", str(args.threads),
                                "--ledger-json", led] + options, check=True)
                wall = time.monotonic() - start
                d = json.load(open(led))
                rmse, bias, own = errors(lsde_io.read_exr(exr), ref, mask, noise)
                print("| %d | %s | %d | %.2f | %.2f | %.4f | %.4f | %+.5f |" % (
                    faces, "smooth" if smooth else "flat", d["beams"]["split"], d["beams"]["seconds"],
                    wall, rmse, own, bias))
                sys.stdout.flush()


if __name__ == "__main__":
    main()
