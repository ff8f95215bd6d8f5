#!/usr/bin/env python3
"""Gives the named meshes of a glTF file vertex normals, as "shade smooth" in
Blender does, and writes the result with its buffers embedded.

    bench/shade_smooth.py IN.gltf OUT.gltf MESH [MESH...] [--radial]

Normals are the area-weighted mean of the faces around each vertex (shared
vertices only: a mesh whose faces do not share vertices stays flat), or with
--radial the direction from the centre of the mesh's bounds (the exact normals
of a tessellated sphere, or of a cylinder's side about its axis y with
--radial-y). Standard library only.
"""
import base64
import json
import math
import struct
import sys


def read_buffer(gltf, index, base):
    uri = gltf["buffers"][index]["uri"]
    if uri.startswith("data:"):
        return bytearray(base64.b64decode(uri.split(",", 1)[1]))
    with open(base + "/" + uri, "rb") as f:
        return bytearray(f.read())


def accessor_values(gltf, buffers, index):
    acc = gltf["accessors"][index]
    view = gltf["bufferViews"][acc["bufferView"]]
    data = buffers[view["buffer"]]
    start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
    width = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[acc["type"]]
    fmt = {5126: "f", 5125: "I", 5123: "H", 5121: "B"}[acc["componentType"]]
    size = struct.calcsize(fmt)
    stride = view.get("byteStride", size * width)
    return [struct.unpack_from("<" + fmt * width, data, start + i * stride) for i in range(acc["count"])]


def normalise(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v) if n > 0 else (0.0, 1.0, 0.0)


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    radial = "--radial" in argv
    radial_y = "--radial-y" in argv
    if len(args) < 3:
        sys.exit(__doc__)
    src, dst, names = args[0], args[1], set(args[2:])
    base = src.rsplit("/", 1)[0] if "/" in src else "."
    gltf = json.load(open(src))
    buffers = [read_buffer(gltf, i, base) for i in range(len(gltf["buffers"]))]
    found = set()
    for mesh in gltf["meshes"]:
        if mesh.get("name") not in names:
            continue
        found.add(mesh["name"])
        for prim in mesh["primitives"]:
            pos = accessor_values(gltf, buffers, prim["attributes"]["POSITION"])
            idx = [i[0] for i in accessor_values(gltf, buffers, prim["indices"])]
            lo = [min(p[k] for p in pos) for k in range(3)]
            hi = [max(p[k] for p in pos) for k in range(3)]
            centre = [(a + b) / 2 for a, b in zip(lo, hi)]
            normals = [[0.0, 0.0, 0.0] for _ in pos]
            for t in range(0, len(idx), 3):
                a, b, c = (pos[idx[t + k]] for k in range(3))
                u = [b[k] - a[k] for k in range(3)]
                v = [c[k] - a[k] for k in range(3)]
                n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
                for k in range(3):
                    for j in range(3):
                        normals[idx[t + k]][j] += n[j]
            out = []
            for p, n in zip(pos, normals):
                if radial or radial_y:
                    d = [p[k] - centre[k] for k in range(3)]
                    if radial_y:
                        d[1] = 0.0
                    out.append(normalise(d))
                else:
                    out.append(normalise(n))
            blob = b"".join(struct.pack("<3f", *n) for n in out)
            buffers.append(bytearray(blob))
            gltf["buffers"].append({"byteLength": len(blob)})
            gltf["bufferViews"].append({"buffer": len(gltf["buffers"]) - 1, "byteLength": len(blob)})
            gltf["accessors"].append({"bufferView": len(gltf["bufferViews"]) - 1, "componentType": 5126,
                                      "count": len(out), "type": "VEC3"})
            prim["attributes"]["NORMAL"] = len(gltf["accessors"]) - 1
    missing = names - found
    if missing:
        sys.exit(f"{src}: no mesh named {', '.join(sorted(missing))}")
    for i, b in enumerate(buffers):
        gltf["buffers"][i] = {"byteLength": len(b),
                              "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(b)).decode()}
    with open(dst + ".part", "w") as f:
        json.dump(gltf, f)
    import os
    os.replace(dst + ".part", dst)


if __name__ == "__main__":
    main(sys.argv)
