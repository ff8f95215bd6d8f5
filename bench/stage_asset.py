#!/usr/bin/env python3
"""Stages a glTF asset as a new user would render it: the asset as shipped plus
a sun, a camera framing it and a two-triangle floor at its lowest point.

    stage_asset.py IN.gltf|IN.glb OUT.gltf [--scale S] [--offset X,Y,Z]
                   [--no-floor] [--strip-textures [--smooth-glass]]

Sample assets come without lights or cameras (frustra needs both) and float in
space (caustics and shadows need somewhere to land). The additions are named
added_sun, added_camera and added_floor. The asset's own nodes go under one
added_root node, which --scale and --offset move (a model in kilometres, or 1 km
off the origin: what a user's scene does to it). Buffers and images stay where
they are: OUT refers to them by path relative to itself (a .glb's binary chunk
is written beside OUT as OUT.bin). Only the JSON is read; bounds come from the
POSITION accessors' min and max, as the glTF spec requires them.
"""
import argparse
import base64
import json
import math
import os
import struct
import sys


def fail(msg):
    sys.exit(f"stage_asset: {msg}")


def read_asset(path):
    """The JSON and, for a .glb, its binary chunk."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] != b"glTF":
        return json.loads(data), None
    _, _, length = struct.unpack_from("<III", data, 0)
    offset, doc, binary = 12, None, None
    while offset < length:
        chunk_length, chunk_type = struct.unpack_from("<II", data, offset)
        body = data[offset + 8: offset + 8 + chunk_length]
        if chunk_type == 0x4E4F534A:
            doc = json.loads(body)
        elif chunk_type == 0x004E4942:
            binary = body
        offset += 8 + chunk_length
    if doc is None:
        fail(f"{path}: no JSON chunk")
    return doc, binary


def mat_mul(a, b):  # column-major 4x4, as glTF stores them
    return [sum(a[k * 4 + r] * b[c * 4 + k] for k in range(4)) for c in range(4) for r in range(4)]


def node_matrix(node):
    if "matrix" in node:
        return list(node["matrix"])
    t = node.get("translation", [0, 0, 0])
    x, y, z, w = node.get("rotation", [0, 0, 0, 1])
    s = node.get("scale", [1, 1, 1])
    r = [1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w),
         2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
         2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)]
    return [r[0] * s[0], r[1] * s[0], r[2] * s[0], 0,
            r[3] * s[1], r[4] * s[1], r[5] * s[1], 0,
            r[6] * s[2], r[7] * s[2], r[8] * s[2], 0,
            t[0], t[1], t[2], 1]


def transform(m, p):
    return [m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r] for r in range(3)]


def bounds(doc, roots):
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    identity = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
    stack = [(n, identity) for n in roots]
    seen = 0
    while stack:
        index, parent = stack.pop()
        seen += 1
        if seen > 100000:
            fail("node hierarchy too deep or cyclic")
        node = doc["nodes"][index]
        m = mat_mul(parent, node_matrix(node))
        if "mesh" in node:
            for prim in doc["meshes"][node["mesh"]]["primitives"]:
                acc = doc["accessors"][prim["attributes"]["POSITION"]]
                if "min" not in acc or "max" not in acc:
                    fail(f"accessors[{prim['attributes']['POSITION']}]: POSITION without min/max")
                a, b = acc["min"], acc["max"]
                for i in range(8):
                    q = transform(m, [b[k] if i >> k & 1 else a[k] for k in range(3)])
                    lo = [min(lo[k], q[k]) for k in range(3)]
                    hi = [max(hi[k], q[k]) for k in range(3)]
        stack.extend((c, m) for c in node.get("children", []))
    if lo[0] == math.inf:
        fail("the scene has no mesh")
    return lo, hi


def look_at_matrix(eye, target):
    """A camera (or light) node at eye looking along -Z at target, +Y up."""
    f = [target[k] - eye[k] for k in range(3)]
    n = math.sqrt(sum(x * x for x in f))
    f = [x / n for x in f]
    r = [-f[2], 0.0, f[0]]  # f x up
    n = math.sqrt(sum(x * x for x in r)) or 1.0
    r = [x / n for x in r]
    u = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]]
    return r + [0] + u + [0] + [-x for x in f] + [0] + list(eye) + [1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("--scale", type=float, default=1.0, help="scale the asset by this")
    ap.add_argument("--offset", default="0,0,0", help="then move it by X,Y,Z metres")
    ap.add_argument("--no-floor", action="store_true")
    ap.add_argument("--strip-textures", action="store_true",
                    help="drop images, textures and every reference to them (factors stay)")
    ap.add_argument("--smooth-glass", action="store_true",
                    help="with --strip-textures: transmissive materials get roughness 0 (assets keep glass's "
                         "roughness in the texture just stripped, its factor left at 1)")
    ap.add_argument("--sun-lux", type=float, default=2049.0, help="the sun's illuminance")
    args = ap.parse_args()
    offset = [float(x) for x in args.offset.split(",")]
    if len(offset) != 3:
        fail("--offset takes X,Y,Z")

    doc, binary = read_asset(args.input)
    in_dir = os.path.dirname(os.path.abspath(args.input))
    out_dir = os.path.dirname(os.path.abspath(args.output))
    for i, buf in enumerate(doc.get("buffers", [])):
        if "uri" in buf and not buf["uri"].startswith("data:"):
            buf["uri"] = os.path.relpath(os.path.join(in_dir, buf["uri"]), out_dir)
        elif "uri" not in buf:
            if binary is None:
                fail(f"buffers[{i}] has no uri and the file no binary chunk")
            bin_path = os.path.splitext(args.output)[0] + ".bin"
            with open(bin_path, "wb") as f:
                f.write(binary)
            buf["uri"] = os.path.basename(bin_path)
    for img in doc.get("images", []):
        if "uri" in img and not img["uri"].startswith("data:"):
            img["uri"] = os.path.relpath(os.path.join(in_dir, img["uri"]), out_dir)
    if args.strip_textures:
        for key in ("images", "textures", "samplers"):
            doc.pop(key, None)

        def strip(obj):  # every "...Texture" reference, wherever an extension put it
            if isinstance(obj, dict):
                for k in [k for k in obj if k.endswith("Texture")]:
                    del obj[k]
                for v in obj.values():
                    strip(v)
        for m in doc.get("materials", []):
            strip(m)
            if args.smooth_glass and "KHR_materials_transmission" in m.get("extensions", {}):
                m.setdefault("pbrMetallicRoughness", {})["roughnessFactor"] = 0.0
        for key in ("extensionsUsed", "extensionsRequired"):
            kept = [e for e in doc.get(key, []) if e != "KHR_texture_transform"]
            if kept:
                doc[key] = kept
            else:
                doc.pop(key, None)

    scene_index = doc.get("scene", 0)
    scene = doc["scenes"][scene_index]
    nodes = doc.setdefault("nodes", [])
    root = len(nodes)
    nodes.append({"name": "added_root", "children": list(scene.get("nodes", [])),
                  "matrix": [args.scale, 0, 0, 0, 0, args.scale, 0, 0, 0, 0, args.scale, 0] + offset + [1]})
    scene["nodes"] = [root]
    lo, hi = bounds(doc, [root])
    centre = [(lo[k] + hi[k]) / 2 for k in range(3)]
    radius = 0.5 * math.sqrt(sum((hi[k] - lo[k]) ** 2 for k in range(3)))

    # The floor: the asset's footprint three times over, at its lowest point.
    if not args.no_floor:
        half = 1.5 * max(hi[0] - lo[0], hi[2] - lo[2], 1e-3 * radius)
        y = lo[1]
        quad = [(centre[0] - half, y, centre[2] - half), (centre[0] - half, y, centre[2] + half),
                (centre[0] + half, y, centre[2] + half), (centre[0] + half, y, centre[2] - half)]
        data = b"".join(struct.pack("<3f", *p) for p in quad) + struct.pack("<6H", 0, 1, 2, 0, 2, 3)
        buffers = doc.setdefault("buffers", [])
        buffers.append({"byteLength": len(data),
                        "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()})
        views = doc.setdefault("bufferViews", [])
        views.append({"buffer": len(buffers) - 1, "byteOffset": 0, "byteLength": 48})
        views.append({"buffer": len(buffers) - 1, "byteOffset": 48, "byteLength": 12})
        accessors = doc.setdefault("accessors", [])
        lo32 = [struct.unpack("<f", struct.pack("<f", min(p[k] for p in quad)))[0] for k in range(3)]
        hi32 = [struct.unpack("<f", struct.pack("<f", max(p[k] for p in quad)))[0] for k in range(3)]
        accessors.append({"bufferView": len(views) - 2, "componentType": 5126, "count": 4, "type": "VEC3",
                          "min": lo32, "max": hi32})
        accessors.append({"bufferView": len(views) - 1, "componentType": 5123, "count": 6, "type": "SCALAR"})
        materials = doc.setdefault("materials", [])
        materials.append({"name": "added_floor", "pbrMetallicRoughness": {
            "baseColorFactor": [0.8, 0.8, 0.8, 1], "metallicFactor": 0, "roughnessFactor": 1}})
        meshes = doc.setdefault("meshes", [])
        meshes.append({"name": "added_floor", "primitives": [
            {"attributes": {"POSITION": len(accessors) - 2}, "indices": len(accessors) - 1,
             "material": len(materials) - 1}]})
        scene["nodes"].append(len(nodes))
        nodes.append({"name": "added_floor", "mesh": len(meshes) - 1})

    # The sun, from above and to one side, so that shadows fall on the floor.
    ext = doc.setdefault("extensions", {}).setdefault("KHR_lights_punctual", {})
    lights = ext.setdefault("lights", [])
    lights.append({"name": "added_sun", "type": "directional", "intensity": args.sun_lux, "color": [1, 1, 1]})
    sun_from = [centre[0] + 0.36 * radius, centre[1] + 0.8 * radius, centre[2] + 0.48 * radius]
    scene["nodes"].append(len(nodes))
    nodes.append({"name": "added_sun", "matrix": look_at_matrix(sun_from, centre),
                  "extensions": {"KHR_lights_punctual": {"light": len(lights) - 1}}})
    used = doc.setdefault("extensionsUsed", [])
    if "KHR_lights_punctual" not in used:
        used.append("KHR_lights_punctual")

    # The camera: the bounding sphere fills the height of the view.
    yfov, aspect = 0.6, 4.0 / 3.0
    distance = 1.1 * radius / math.sin(yfov / 2)
    eye = [centre[0] + 0.30 * distance, centre[1] + 0.39 * distance, centre[2] + 0.87 * distance]
    cameras = doc.setdefault("cameras", [])
    cameras.insert(0, {"name": "added_camera", "type": "perspective", "perspective": {
        "yfov": yfov, "aspectRatio": aspect, "znear": 1e-3 * distance, "zfar": 100 * distance}})
    for n in nodes:
        if "camera" in n:
            n["camera"] += 1
    scene["nodes"].append(len(nodes))
    nodes.append({"name": "added_camera", "camera": 0, "matrix": look_at_matrix(eye, centre)})

    with open(args.output, "w") as f:
        json.dump(doc, f)
    tris = 0
    for n in nodes:
        if "mesh" in n:
            for p in doc["meshes"][n["mesh"]]["primitives"]:
                tris += doc["accessors"][p["indices"]]["count"] // 3 if "indices" in p else \
                    doc["accessors"][p["attributes"]["POSITION"]]["count"] // 3
    print(f"{args.output}: bounds {[round(x, 6) for x in lo]} .. {[round(x, 6) for x in hi]}, "
          f"about {tris} triangles")


if __name__ == "__main__":
    main()
