#!/usr/bin/env python3
"""Writes the small glTF fixtures of data/loader/ and data/bad/ that the tests load.

Run from anywhere: python3 data/make_fixtures.py. The files are committed; this
script is their source, kept so that each can be regenerated or varied.
"""
import base64, json, math, os, struct

HERE = os.path.dirname(os.path.abspath(__file__))


def gltf(meshes, nodes, buffers, accessors, views, lights=None, cameras=None, materials=None,
         extra=None):
    g = {"asset": {"version": "2.0", "generator": "frustra make_fixtures.py"},
         "scene": 0, "scenes": [{"nodes": [i for i, n in enumerate(nodes) if not n.pop("_child", False)]}],
         "nodes": nodes, "meshes": meshes, "accessors": accessors, "bufferViews": views,
         "buffers": buffers}
    if lights is not None:
        g["extensionsUsed"] = ["KHR_lights_punctual"]
        g["extensions"] = {"KHR_lights_punctual": {"lights": lights}}
    if cameras is not None:
        g["cameras"] = cameras
    if materials is not None:
        g["materials"] = materials
    g.update(extra or {})
    return g


class Buffer:
    def __init__(self):
        self.data = b""
        self.views = []
        self.accessors = []

    def add(self, fmt, rows, ctype, atype, target=None):
        blob = b"".join(struct.pack("<" + fmt, *r) if isinstance(r, (tuple, list)) else struct.pack("<" + fmt, r) for r in rows)
        while len(self.data) % 4:
            self.data += b"\0"
        self.views.append({"buffer": 0, "byteOffset": len(self.data), "byteLength": len(blob)})
        self.data += blob
        self.accessors.append({"bufferView": len(self.views) - 1, "componentType": ctype,
                               "count": len(rows), "type": atype})
        return len(self.accessors) - 1

    def positions(self, pts):
        return self.add("3f", pts, 5126, "VEC3")

    def indices(self, idx):
        return self.add("I", idx, 5125, "SCALAR")

    def buffers(self):
        return [{"byteLength": len(self.data),
                 "uri": "data:application/octet-stream;base64," + base64.b64encode(self.data).decode()}]


def light_node(index, pos):
    return {"name": "light%d" % index, "translation": list(pos),
            "extensions": {"KHR_lights_punctual": {"light": index}}}


def camera_node(pos, rot=(0, 0, 0, 1)):
    return {"name": "cam", "camera": 0, "translation": list(pos), "rotation": list(rot)}


CAMERA = [{"type": "perspective", "name": "cam",
           "perspective": {"yfov": 0.9, "aspectRatio": 1.5, "znear": 0.01}}]
FLOOR = [(-1, 0, -1), (-1, 0, 1), (1, 0, 1), (1, 0, -1)]


def write(path, g):
    with open(os.path.join(HERE, path), "w") as f:
        json.dump(g, f, indent=1)
        f.write("\n")


def strip_and_fan():
    # The same unit floor as a TRIANGLE_STRIP (mode 5, non-indexed) and a
    # TRIANGLE_FAN (mode 6, indexed), side by side.
    b = Buffer()
    strip = b.positions([(-1, 0, -1), (-1, 0, 1), (0, 0, -1), (0, 0, 1)])
    # Fan triangles are (v[i+1], v[i+2], v[0]): the ring runs clockwise seen
    # from +y so that each is counter-clockwise (front side up).
    fan_pos = b.positions([(0.5, 0, 0), (0, 0, -1), (0, 0, 1), (1, 0, 1), (1, 0, -1)])
    fan_idx = b.indices([0, 1, 2, 3, 4, 1])
    meshes = [{"primitives": [{"attributes": {"POSITION": strip}, "mode": 5},
                              {"attributes": {"POSITION": fan_pos}, "indices": fan_idx, "mode": 6}]}]
    nodes = [{"mesh": 0}, light_node(0, (0, 1, 0)), camera_node((0, 1, 3))]
    write("loader/strip_fan.gltf", gltf(meshes, nodes, b.buffers(), b.accessors, b.views,
                                        [{"type": "point", "intensity": 683.0}], CAMERA))


def hierarchy():
    # A floor under a parent with TRS and a child with a matrix; a mirrored
    # (negative-scale) instance must keep its front side up.
    b = Buffer()
    p = b.positions(FLOOR)
    i = b.indices([0, 1, 2, 0, 2, 3])
    meshes = [{"primitives": [{"attributes": {"POSITION": p}, "indices": i}]}]
    half = math.sqrt(0.5)
    nodes = [{"name": "parent", "translation": [10, 0, 0], "rotation": [0, half, 0, half],
              "scale": [2, 2, 2], "children": [1, 2]},
             {"name": "child", "_child": True,
              "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0.5, 0, 1], "mesh": 0},
             {"name": "mirrored", "_child": True, "scale": [-1, 1, 1], "translation": [0, 0, 3], "mesh": 0},
             light_node(0, (10, 3, 0)), camera_node((10, 3, 8))]
    write("loader/hierarchy.gltf", gltf(meshes, nodes, b.buffers(), b.accessors, b.views,
                                        [{"type": "point", "intensity": 683.0}], CAMERA))


def blender_like():
    # What Blender's exporter writes: KHR_lights_punctual required, defaults
    # omitted, flat shading as unshared vertices with NORMALs, doubleSided.
    b = Buffer()
    tris = [((-1, 0, -1), (-1, 0, 1), (1, 0, 1)), ((-1, 0, -1), (1, 0, 1), (1, 0, -1))]
    pts = [p for t in tris for p in t]
    p = b.positions(pts)
    n = b.add("3f", [(0, 1, 0)] * len(pts), 5126, "VEC3")
    i = b.add("H", list(range(len(pts))), 5123, "SCALAR")
    meshes = [{"name": "Plane", "primitives": [{"attributes": {"POSITION": p, "NORMAL": n}, "indices": i, "material": 0}]}]
    nodes = [{"name": "Plane", "mesh": 0},
             {"name": "Light", "rotation": [-half_sqrt(), 0, 0, half_sqrt()], "translation": [0, 1.5, 0],
              "extensions": {"KHR_lights_punctual": {"light": 0}}},
             {"name": "Camera", "camera": 0, "translation": [0, 1, 3]}]
    g = gltf(meshes, nodes, b.buffers(), b.accessors, b.views,
             [{"name": "Light", "type": "spot", "color": [1, 1, 1], "intensity": 543.5,
               "spot": {"outerConeAngle": 0.7}}],
             [{"name": "Camera", "type": "perspective", "perspective": {"yfov": 0.9, "aspectRatio": 1.5, "znear": 0.1, "zfar": 100}}],
             [{"name": "Material", "doubleSided": True, "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1], "metallicFactor": 0}}],
             {"extensionsRequired": ["KHR_lights_punctual"]})
    write("loader/blender_like.gltf", g)


def half_sqrt():
    return math.sqrt(0.5)


def materials():
    # One triangle per material kind: diffuse (defaults), mirror, solid glass,
    # thin glass, rough metal (diffuse with a warning), emissive.
    b = Buffer()
    prims = []
    mats = [
        {"name": "diffuse"},
        {"name": "mirror", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.8, 0.7, 1], "roughnessFactor": 0}},
        {"name": "glass", "pbrMetallicRoughness": {"roughnessFactor": 0},
         "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1},
                        "KHR_materials_ior": {"ior": 2},
                        "KHR_materials_volume": {"thicknessFactor": 0.1}}},
        {"name": "thin", "pbrMetallicRoughness": {"roughnessFactor": 0},
         "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1}}},
        {"name": "rough_metal", "pbrMetallicRoughness": {"roughnessFactor": 0.5}},
        {"name": "lamp", "emissiveFactor": [1, 0.5, 0.25],
         "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4}, "KHR_materials_sheen": {}}},
    ]
    for k in range(len(mats)):
        x = 3.0 * k
        prims.append({"attributes": {"POSITION": b.positions([(x, 0, 0), (x + 1, 0, 0), (x, 0, -1)])}, "material": k})
    meshes = [{"primitives": prims}]
    nodes = [{"mesh": 0}, light_node(0, (0, 2, 0)), camera_node((0, 1, 3))]
    g = gltf(meshes, nodes, b.buffers(), b.accessors, b.views, [{"type": "point", "intensity": 1.0}], CAMERA, mats)
    g["extensionsUsed"] += ["KHR_materials_transmission", "KHR_materials_ior", "KHR_materials_volume",
                            "KHR_materials_emissive_strength", "KHR_materials_sheen"]
    write("loader/materials.gltf", g)


def glb():
    # The minimal valid scene as a binary .glb with its buffer in the BIN chunk.
    b = Buffer()
    p = b.positions(FLOOR)
    i = b.indices([0, 1, 2, 0, 2, 3])
    meshes = [{"primitives": [{"attributes": {"POSITION": p}, "indices": i}]}]
    nodes = [{"mesh": 0}, light_node(0, (0, 1, 0)), camera_node((0, 1, 3))]
    g = gltf(meshes, nodes, [{"byteLength": len(b.data)}], b.accessors, b.views,
             [{"type": "point", "intensity": 683.0}], CAMERA)
    js = json.dumps(g).encode()
    js += b" " * ((4 - len(js) % 4) % 4)
    binary = b.data + b"\0" * ((4 - len(b.data) % 4) % 4)
    body = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    with open(os.path.join(HERE, "loader/floor.glb"), "wb") as f:
        f.write(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)


if __name__ == "__main__":
    strip_and_fan()
    hierarchy()
    blender_like()
    materials()
    glb()
