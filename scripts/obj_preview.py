#!/usr/bin/env python3
"""Draws the edges of an OBJ (as frustra-debug writes it) into a PNG, coloured by
each face's MTL colour: a quick look at a beam tree without a 3D viewer.

    python3 scripts/obj_preview.py tree.obj out.png --eye X Y Z --target X Y Z [--fov DEG] [--size W H]

Standard library only (zlib for the PNG). Lines are drawn additively, so where
many beams overlap the picture is brighter.
"""
import argparse, math, os, struct, zlib


def read_mtl(path):
    colours, name = {}, None
    if not os.path.exists(path):
        return colours
    for line in open(path):
        p = line.split()
        if not p:
            continue
        if p[0] == "newmtl":
            name = p[1]
        elif p[0] == "Kd" and name:
            colours[name] = tuple(float(x) for x in p[1:4])
    return colours


def read_obj(path):
    verts, edges, colours = [], [], {}
    mat = None
    for line in open(path):
        p = line.split()
        if not p:
            continue
        if p[0] == "mtllib":
            colours = read_mtl(os.path.join(os.path.dirname(path), p[1]))
        elif p[0] == "usemtl":
            mat = p[1]
        elif p[0] == "v":
            verts.append(tuple(float(x) for x in p[1:4]))
        elif p[0] == "f":
            idx = [int(t.split("/")[0]) for t in p[1:]]
            idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
            c = colours.get(mat, (1.0, 1.0, 1.0))
            for a, b in zip(idx, idx[1:] + idx[:1]):
                if a < b:  # each edge of a closed shell once (its two faces list it both ways)
                    edges.append((verts[a], verts[b], c))
    return edges


def sub(a, b): return (a[0] - b[0], a[1] - b[1], a[2] - b[2])
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
def cross(a, b): return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
def norm(a):
    l = math.sqrt(dot(a, a))
    return (a[0] / l, a[1] / l, a[2] / l)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("obj")
    ap.add_argument("png")
    ap.add_argument("--eye", type=float, nargs=3, required=True)
    ap.add_argument("--target", type=float, nargs=3, required=True)
    ap.add_argument("--fov", type=float, default=50.0)
    ap.add_argument("--size", type=int, nargs=2, default=(800, 533))
    ap.add_argument("--gain", type=float, default=0.35, help="brightness added per line")
    a = ap.parse_args()
    w, h = a.size
    fwd = norm(sub(a.target, a.eye))
    right = norm(cross(fwd, (0.0, 1.0, 0.0)))
    up = cross(right, fwd)
    f = 0.5 * h / math.tan(math.radians(a.fov) / 2)
    img = [[0.0] * (3 * w) for _ in range(h)]

    def project(p):
        d = sub(p, a.eye)
        z = dot(d, fwd)
        if z <= 1e-6:
            return None
        return (w / 2 + f * dot(d, right) / z, h / 2 - f * dot(d, up) / z)

    for p, q, c in read_obj(a.obj):
        s, t = project(p), project(q)
        if s is None or t is None:
            continue
        n = int(max(abs(t[0] - s[0]), abs(t[1] - s[1]))) + 1
        if n > 4 * (w + h):
            continue
        for k in range(n + 1):
            x = int(s[0] + (t[0] - s[0]) * k / n)
            y = int(s[1] + (t[1] - s[1]) * k / n)
            if 0 <= x < w and 0 <= y < h:
                row = img[y]
                for ch in range(3):
                    row[3 * x + ch] += a.gain * c[ch]
    raw = b"".join(b"\0" + bytes(min(255, int(255 * v)) for v in row) for row in img)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) + \
        chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    open(a.png, "wb").write(png)


if __name__ == "__main__":
    main()
