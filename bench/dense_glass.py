#!/usr/bin/env python3
"""Writes a dense glass solid on a floor under the sun, for the light-pass
benchmarks: a tessellated sphere (a UV sphere of about N triangles) or a cube
whose faces are tessellated into about N triangles, resting 1e-9 m above a
two-triangle floor, ior 1.5, solid (KHR_materials_volume).

    dense_glass.py --shape sphere|cube --triangles N OUT.gltf

The sphere is what a smooth-shaded glass ball exported from a modeller is; the
cube is the worst case for the beam tree: light enters its top and meets its
sides past the critical angle, and each internal reflection fragments on every
facet of a face.
"""
import argparse
import json
import math
import os
import struct


def sphere(n):
    rings = max(2, int(math.sqrt(n / 4)))
    segments = 2 * rings
    pts, tris = [], []
    for i in range(rings + 1):
        th = math.pi * i / rings
        for j in range(segments):
            ph = 2 * math.pi * j / segments
            pts.append((0.5 * math.sin(th) * math.cos(ph), 0.5 + 1e-9 + 0.5 * math.cos(th),
                        0.5 * math.sin(th) * math.sin(ph)))
    for i in range(rings):
        for j in range(segments):
            a, b = i * segments + j, i * segments + (j + 1) % segments
            c, d = (i + 1) * segments + (j + 1) % segments, (i + 1) * segments + j
            if i > 0:
                tris.append((a, c, b))
            if i < rings - 1:
                tris.append((a, d, c))
    return pts, tris


def cube(n):
    k = max(1, int(math.sqrt(n / 12)))
    pts, tris = [], []
    y0 = 1e-9
    # origin, u, v with u x v pointing out of the cube [-0.5, 0.5] x [y0, 1] x [-0.5, 0.5]
    faces = [((-0.5, y0, -0.5), (1, 0, 0), (0, 0, 1)), ((-0.5, 1, -0.5), (0, 0, 1), (1, 0, 0)),
             ((-0.5, y0, -0.5), (0, 1 - y0, 0), (1, 0, 0)), ((-0.5, y0, 0.5), (1, 0, 0), (0, 1 - y0, 0)),
             ((-0.5, y0, -0.5), (0, 0, 1), (0, 1 - y0, 0)), ((0.5, y0, -0.5), (0, 1 - y0, 0), (0, 0, 1))]
    for o, u, v in faces:
        base = len(pts)
        for i in range(k + 1):
            for j in range(k + 1):
                pts.append(tuple(o[c] + u[c] * i / k + v[c] * j / k for c in range(3)))
        for i in range(k):
            for j in range(k):
                a = base + i * (k + 1) + j
                b, c, d = a + k + 1, a + k + 2, a + 1
                tris += [(a, b, c), (a, c, d)]
    return pts, tris


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--shape", choices=["sphere", "cube"], default="sphere")
    ap.add_argument("--triangles", type=int, default=200000)
    ap.add_argument("output")
    args = ap.parse_args()
    pts, tris = (sphere if args.shape == "sphere" else cube)(args.triangles)
    base, h = len(pts), 3.0
    pts += [(-h, 0, -h), (-h, 0, h), (h, 0, h), (h, 0, -h)]
    floor = [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    data = b"".join(struct.pack("<3f", *p) for p in pts)
    glass = b"".join(struct.pack("<3I", *t) for t in tris)
    ground = b"".join(struct.pack("<3I", *t) for t in floor)
    bin_path = os.path.splitext(args.output)[0] + ".bin"
    with open(bin_path, "wb") as f:
        f.write(data + glass + ground)
    lo = [min(p[c] for p in pts) for c in range(3)]
    hi = [max(p[c] for p in pts) for c in range(3)]
    views = [(0, len(data)), (len(data), len(glass)), (len(data) + len(glass), len(ground))]
    doc = {
        "asset": {"version": "2.0", "generator": "frustra bench/dense_glass.py"},
        "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_transmission", "KHR_materials_volume",
                           "KHR_materials_ior"],
        "extensions": {"KHR_lights_punctual": {"lights": [{"type": "directional", "intensity": 1000}]}},
        "scene": 0, "scenes": [{"nodes": [0, 1, 2, 3]}],
        "nodes": [{"mesh": 0}, {"mesh": 1},
                  {"extensions": {"KHR_lights_punctual": {"light": 0}},
                   "rotation": [-0.3535, 0.1464, 0.0612, 0.9217]},
                  {"camera": 0, "translation": [1.2, 1.5, 3.0], "rotation": [-0.2, 0.17, 0.035, 0.96]}],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.7, "aspectRatio": 4 / 3, "znear": 0.01}}],
        "materials": [
            {"name": "glass", "pbrMetallicRoughness": {"metallicFactor": 0, "roughnessFactor": 0},
             "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1},
                            "KHR_materials_volume": {"thicknessFactor": 1}, "KHR_materials_ior": {"ior": 1.5}}},
            {"name": "floor", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1], "metallicFactor": 0,
                                                       "roughnessFactor": 1}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]},
                   {"primitives": [{"attributes": {"POSITION": 0}, "indices": 2, "material": 1}]}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": len(pts), "type": "VEC3", "min": lo,
                       "max": hi},
                      {"bufferView": 1, "componentType": 5125, "count": 3 * len(tris), "type": "SCALAR"},
                      {"bufferView": 2, "componentType": 5125, "count": 6, "type": "SCALAR"}],
        "bufferViews": [{"buffer": 0, "byteOffset": o, "byteLength": n} for o, n in views],
        "buffers": [{"byteLength": len(data) + len(glass) + len(ground), "uri": os.path.basename(bin_path)}],
    }
    with open(args.output, "w") as f:
        json.dump(doc, f)
    print(f"{args.output}: {len(tris)} glass triangles")


if __name__ == "__main__":
    main()
