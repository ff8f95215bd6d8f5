#!/usr/bin/env python3
"""Writes the scenes of data/scenes/ and the small glTF fixtures of data/loader/.

Run from anywhere: python3 data/make_scenes.py. The files are committed; this
script is their source, kept so that each can be regenerated or varied.
"""
import base64, json, math, os, struct, zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def gltf(meshes, nodes, buffers, accessors, views, lights=None, cameras=None, materials=None,
         extra=None):
    g = {"asset": {"version": "2.0", "generator": "frustra make_scenes.py"},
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


def smooth():
    # Vertex normals: a quad whose shared vertices lean outwards (smooth),
    # instanced stretched along x and mirrored; and a triangle whose normals
    # are zero (unusable: flat, with a warning).
    b = Buffer()
    corners = [(-1, 0, -1), (-1, 0, 1), (1, 0, 1), (1, 0, -1)]
    p = b.positions(corners)
    n = b.add("3f", [normalise((x, 4, z)) for x, _, z in corners], 5126, "VEC3")
    i = b.indices([0, 1, 2, 0, 2, 3])
    q = b.positions([(3, 0, -1), (3, 0, 1), (5, 0, 1)])
    z = b.add("3f", [(0, 0, 0)] * 3, 5126, "VEC3")
    meshes = [{"name": "Smooth", "primitives": [{"attributes": {"POSITION": p, "NORMAL": n}, "indices": i}]},
              {"name": "Broken", "primitives": [{"attributes": {"POSITION": q, "NORMAL": z}}]}]
    nodes = [{"name": "stretched", "mesh": 0, "scale": [2, 1, 1]},
             {"name": "mirrored", "mesh": 0, "scale": [-1, 1, 1], "translation": [0, 0, 5]},
             {"name": "broken", "mesh": 1},
             light_node(0, (0, 3, 0)), camera_node((0, 3, 8))]
    write("loader/smooth.gltf", gltf(meshes, nodes, b.buffers(), b.accessors, b.views,
                                     [{"type": "point", "intensity": 683.0}], CAMERA))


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


def png(rows):
    """An 8-bit RGB PNG from rows of (r, g, b) texels, top row first."""
    raw = b"".join(b"\0" + bytes(c for px in row for c in px) for row in rows)
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    head = struct.pack(">IIBBBBB", len(rows[0]), len(rows), 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", head) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


# The checker texture of loader/checker.gltf and the pool scene: 2 x 2 texels.
CHECKER = [[(255, 255, 255), (64, 128, 192)], [(64, 128, 192), (255, 255, 255)]]


def checker():
    # A 4 m floor whose uv runs 0..4 (8 x 8 checks of 0.5 m, NEAREST, REPEAT)
    # under a radiometric directional light of 2 W/m^2 straight down, and a
    # camera straight down from 6 m.
    b = Buffer()
    pos = b.positions([(-2, 0, -2), (-2, 0, 2), (2, 0, 2), (2, 0, -2)])
    uv = b.add("2f", [(0, 0), (0, 4), (4, 4), (4, 0)], 5126, "VEC2")
    idx = b.indices([0, 1, 2, 0, 2, 3])
    meshes = [{"name": "floor", "primitives": [{"attributes": {"POSITION": pos, "TEXCOORD_0": uv},
                                                "indices": idx, "material": 0}]}]
    mats = [{"name": "checker", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.9, 0.9, 1],
             "metallicFactor": 0, "baseColorTexture": {"index": 0}}}]
    extra = {"textures": [{"name": "checks", "source": 0, "sampler": 0}],
             "samplers": [{"magFilter": 9728, "minFilter": 9728, "wrapS": 10497, "wrapT": 10497}],
             "images": [{"uri": "data:image/png;base64," + base64.b64encode(png(CHECKER)).decode()}]}
    nodes = [{"name": "floor", "mesh": 0},
             {"name": "sun", "rotation": [-math.sqrt(0.5), 0, 0, math.sqrt(0.5)],
              "extensions": {"KHR_lights_punctual": {"light": 0}}},
             {"name": "cam", "camera": 0, "translation": [0, 6, 0], "rotation": [-math.sqrt(0.5), 0, 0, math.sqrt(0.5)]}]
    lights = [{"name": "sun", "type": "directional", "color": [1, 1, 1], "intensity": 2.0}]
    cams = [{"type": "perspective", "name": "cam", "perspective": {"yfov": 0.6, "aspectRatio": 1.0, "znear": 0.01}}]
    write("loader/checker.gltf", gltf(meshes, nodes, b.buffers(), b.accessors, b.views, lights, cams, mats, extra))


def box(center, size, yaw=0.0):
    """The 12 outward-facing triangles of a box rotated by `yaw` about +y."""
    cx, cy, cz = center
    sx, sy, sz = (s / 2 for s in size)
    c, s_ = math.cos(yaw), math.sin(yaw)
    def p(x, y, z):
        return (cx + c * x + s_ * z, cy + y, cz - s_ * x + c * z)
    corners = [p(x, y, z) for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = []
    for a, b, c_, d in faces:
        tris += [(corners[a], corners[b], corners[c_]), (corners[a], corners[c_], corners[d])]
    return tris


def icosphere(center, radius, levels):
    t = (1 + 5 ** 0.5) / 2
    verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t),
             (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    def norm(v):
        l = math.sqrt(sum(x * x for x in v))
        return tuple(x / l for x in v)
    tris = [tuple(norm(verts[i]) for i in f) for f in faces]
    for _ in range(levels):
        out = []
        for a, b, c in tris:
            ab = norm(tuple((x + y) / 2 for x, y in zip(a, b)))
            bc = norm(tuple((x + y) / 2 for x, y in zip(b, c)))
            ca = norm(tuple((x + y) / 2 for x, y in zip(c, a)))
            out += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
        tris = out
    return [tuple(tuple(center[k] + radius * v[k] for k in range(3)) for v in t) for t in tris]


def quad(a, b, c, d):
    return [(a, b, c), (a, c, d)]


def look_at_quaternion(eye, target):
    """Rotation (x, y, z, w) turning -Z toward target with +Y up."""
    f = [t - e for t, e in zip(target, eye)]
    l = math.sqrt(sum(x * x for x in f))
    f = [x / l for x in f]
    r = [-f[2], 0.0, f[0]]  # f x up
    l = math.sqrt(sum(x * x for x in r))
    r = [x / l for x in r]
    u = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]]
    m = [[r[0], u[0], -f[0]], [r[1], u[1], -f[1]], [r[2], u[2], -f[2]]]  # columns x, y, z
    tr = m[0][0] + m[1][1] + m[2][2]
    w = math.sqrt(max(0.0, 1 + tr)) / 2
    x = (m[2][1] - m[1][2]) / (4 * w)
    y = (m[0][2] - m[2][0]) / (4 * w)
    z = (m[1][0] - m[0][1]) / (4 * w)
    return [x, y, z, w]


def shadows_room():
    # A corner of a room with a box, a tall block, a faceted sphere and a thin
    # column under a warm point light and a cool spot light: hard, exact
    # shadows, coloured where only one light reaches.
    objects = [
        ("floor", quad((-3, 0, -3), (-3, 0, 3), (3, 0, 3), (3, 0, -3)), 0),
        ("back_wall", quad((-3, 0, -3), (3, 0, -3), (3, 3, -3), (-3, 3, -3)), 1),
        ("left_wall", quad((-3, 0, -3), (-3, 3, -3), (-3, 3, 3), (-3, 0, 3)), 1),
        ("box", box((-0.9, 0.4, -0.6), (0.8, 0.8, 0.8), 0.5), 2),
        ("block", box((0.9, 0.75, -1.4), (0.5, 1.5, 0.5), -0.3), 3),
        ("sphere", icosphere((0.4, 0.55, 0.6), 0.55, 2), 4),
        ("column", box((-1.9, 1.0, 0.9), (0.15, 2.0, 0.15), 0.2), 3),
    ]
    mats = [
        {"name": "floor", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.78, 1], "metallicFactor": 0}},
        {"name": "wall", "pbrMetallicRoughness": {"baseColorFactor": [0.75, 0.72, 0.7, 1], "metallicFactor": 0}},
        {"name": "red", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.22, 0.15, 1], "metallicFactor": 0}},
        {"name": "teal", "pbrMetallicRoughness": {"baseColorFactor": [0.15, 0.55, 0.6, 1], "metallicFactor": 0}},
        {"name": "white", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.9, 0.9, 1], "metallicFactor": 0}},
    ]
    b = Buffer()
    meshes, nodes = [], []
    for name, tris, mat in objects:
        pts = [p for t in tris for p in t]
        acc = b.positions(pts)
        meshes.append({"name": name, "primitives": [{"attributes": {"POSITION": acc}, "material": mat}]})
        nodes.append({"name": name, "mesh": len(meshes) - 1})
    spot_pos = (2.4, 3.2, 2.2)
    nodes.append({"name": "warm_light", "translation": [-1.2, 2.6, 1.8],
                  "extensions": {"KHR_lights_punctual": {"light": 0}}})
    nodes.append({"name": "cool_spot", "translation": list(spot_pos),
                  "rotation": look_at_quaternion(spot_pos, (0.0, 0.0, -0.5)),
                  "extensions": {"KHR_lights_punctual": {"light": 1}}})
    eye = (2.6, 2.3, 4.6)
    nodes.append({"name": "camera", "camera": 0, "translation": list(eye),
                  "rotation": look_at_quaternion(eye, (-0.3, 0.6, -0.6))})
    lights = [{"name": "warm_light", "type": "point", "color": [1.0, 0.78, 0.55], "intensity": 6000.0},
              {"name": "cool_spot", "type": "spot", "color": [0.55, 0.75, 1.0], "intensity": 14000.0,
               "spot": {"innerConeAngle": 0.45, "outerConeAngle": 0.6}}]
    cameras = [{"name": "camera", "type": "perspective",
                "perspective": {"yfov": 0.75, "aspectRatio": 1.5, "znear": 0.05}}]
    write("scenes/shadows_room.gltf", gltf(meshes, nodes, b.buffers(), b.accessors, b.views, lights, cameras, mats))

# --- Showcase scenes -------------------------------------------------------

def diffuse(name, rgb, texture=None, double_sided=False):
    m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(rgb) + [1], "metallicFactor": 0}}
    if texture is not None:
        m["pbrMetallicRoughness"]["baseColorTexture"] = {"index": texture}
    if double_sided:
        m["doubleSided"] = True
    return m


def glass(name, ior, dispersion=0.0, attenuation=None):
    ext = {"KHR_materials_transmission": {"transmissionFactor": 1}, "KHR_materials_ior": {"ior": ior},
           "KHR_materials_volume": {"thicknessFactor": 0.1}}
    if attenuation is not None:
        colour, distance = attenuation
        ext["KHR_materials_volume"].update({"attenuationColor": list(colour), "attenuationDistance": distance})
    if dispersion:
        ext["KHR_materials_dispersion"] = {"dispersion": dispersion}
    return {"name": name, "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0,
                                                     "roughnessFactor": 0}, "extensions": ext}


def mirror(name, reflectance):
    return {"name": name, "pbrMetallicRoughness": {"baseColorFactor": [reflectance] * 3 + [1], "metallicFactor": 1,
                                                     "roughnessFactor": 0}}


def outward(tris, centre):
    """The triangles wound so that their normals point away from `centre`."""
    out = []
    for a, b, c in tris:
        n = cross(sub(b, a), sub(c, a))
        out.append((a, b, c) if sum(x * y for x, y in zip(n, sub(a, centre))) > 0 else (a, c, b))
    return out


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def normalise(v):
    l = math.sqrt(sum(x * x for x in v))
    return tuple(x / l for x in v)


def direction_quaternion(d):
    """Rotation (x, y, z, w) turning -Z onto unit direction d."""
    d = normalise(d)
    a = (0.0, 0.0, -1.0)
    axis = (a[1] * d[2] - a[2] * d[1], a[2] * d[0] - a[0] * d[2], a[0] * d[1] - a[1] * d[0])
    c = sum(x * y for x, y in zip(a, d))
    w = math.sqrt(max(0.0, (1 + c) / 2))
    if w < 1e-9:
        return [0.0, 1.0, 0.0, 0.0]
    return [x / (2 * w) for x in axis] + [w]


def showcase(path, objects, mats, lights, light_nodes, eye, target, yfov, extra=None, extensions=()):
    """objects: (name, triangles, material[, uvs per triangle or None[, normals per triangle]])."""
    b = Buffer()
    meshes, nodes = [], []
    for obj in objects:
        name, tris, mat = obj[:3]
        attrs = {"POSITION": b.positions([p for t in tris for p in t])}
        if len(obj) > 3 and obj[3] is not None:
            attrs["TEXCOORD_0"] = b.add("2f", [uv for t in obj[3] for uv in t], 5126, "VEC2")
        if len(obj) > 4:
            attrs["NORMAL"] = b.add("3f", [n for t in obj[4] for n in t], 5126, "VEC3")
        meshes.append({"name": name, "primitives": [{"attributes": attrs, "material": mat}]})
        nodes.append({"name": name, "mesh": len(meshes) - 1})
    nodes += light_nodes
    nodes.append({"name": "camera", "camera": 0, "translation": list(eye), "rotation": look_at_quaternion(eye, target)})
    cameras = [{"name": "camera", "type": "perspective", "perspective": {"yfov": yfov, "aspectRatio": 1.5, "znear": 0.05}}]
    g = gltf(meshes, nodes, b.buffers(), b.accessors, b.views, lights, cameras, mats, extra)
    g["extensionsUsed"] += list(extensions)
    write(path, g)


def prism_spectrum(path="scenes/prism_spectrum.gltf", lamp=True, slit=0.012, view=None):
    # White sunlight through a slit onto a dispersive flint-like prism (ior 1.6,
    # Abbe number 20) at minimum deviation: a spectrum on the wall. `lamp`: a
    # dim lamp shows the room; `view`: the camera's (eye, target), default
    # looking at the wall through the prism.
    s = 0.3
    h0, h1 = 0.35, 0.85
    A, B, C = (0.0, -s / math.sqrt(3)), (s / 2, s / (2 * math.sqrt(3))), (-s / 2, s / (2 * math.sqrt(3)))
    def P(q, y):
        return (q[0], y, q[1])
    prism = quad(P(C, h0), P(A, h0), P(A, h1), P(C, h1)) + quad(P(A, h0), P(B, h0), P(B, h1), P(A, h1)) + \
        quad(P(B, h0), P(C, h0), P(C, h1), P(B, h1)) + [(P(A, h1), P(B, h1), P(C, h1)), (P(A, h0), P(C, h0), P(B, h0))]
    prism = outward(prism, (0.0, (h0 + h1) / 2, 0.0))
    # Minimum deviation for n = 1.6 in the horizontal plane, tilted a little down.
    i = math.asin(1.6 * math.sin(math.radians(30)))
    ang = math.radians(30) - i
    d = normalise((math.cos(ang), -0.1, math.sin(ang)))
    e = normalise((math.cos(-ang), -0.1, math.sin(-ang)))  # the exit direction, mirrored
    # The slit plate, 0.4 m before the entry face, across the light.
    entry = ((C[0] + A[0]) / 2, (h0 + h1) / 2, (C[1] + A[1]) / 2)
    c0 = tuple(entry[k] - 0.4 * d[k] for k in range(3))
    u = normalise((-d[2], 0.0, d[0]))
    v = normalise((u[1] * d[2] - u[2] * d[1], u[2] * d[0] - u[0] * d[2], u[0] * d[1] - u[1] * d[0]))
    def at(x, y):
        return tuple(c0[k] + u[k] * x + v[k] * y for k in range(3))
    W, H, sw, sh = 5.0, 3.0, slit, 0.16  # plate half-size, slit half-size
    plate = quad(at(-W, -H), at(W, -H), at(W, -sh), at(-W, -sh)) + quad(at(-W, sh), at(W, sh), at(W, H), at(-W, H)) + \
        quad(at(-W, -sh), at(-sw, -sh), at(-sw, sh), at(-W, sh)) + quad(at(sw, -sh), at(W, -sh), at(W, sh), at(sw, sh))
    plate = [(a, c, b_) for a, b_, c in plate] + plate  # seen from both sides
    # The wall, 1.4 m along the exit ray, facing back.
    exit_c = ((A[0] + B[0]) / 2, (h0 + h1) / 2, (A[1] + B[1]) / 2)
    wc = tuple(exit_c[k] + 1.4 * e[k] for k in range(3))
    n = normalise((-e[0], 0.0, -e[2]))
    t = (-n[2], 0.0, n[0])
    def wall_pt(x, y):
        return (wc[0] + t[0] * x, y, wc[2] + t[2] * x)
    wall = quad(wall_pt(1.5, 0), wall_pt(-1.5, 0), wall_pt(-1.5, 2.0), wall_pt(1.5, 2.0))
    wall = outward(wall, tuple(wc[k] + 0.1 * e[k] for k in range(3)))  # facing the prism
    floor = quad((-3, 0, -3), (-3, 0, 4), (4, 0, 4), (4, 0, -3))
    objects = [("floor", floor, 0), ("wall", wall, 1), ("slit_plate", plate, 2), ("prism", prism, 3)]
    mats = [diffuse("floor", (0.35, 0.35, 0.38)), diffuse("wall", (0.85, 0.85, 0.85)), diffuse("plate", (0.02, 0.02, 0.02)),
            glass("flint", 1.6, dispersion=1.0)]
    # A dim warm lamp above shows the room; the sun through the slit makes the spectrum.
    lights = [{"name": "sun", "type": "directional", "color": [1, 1, 1], "intensity": 25000.0},
              {"name": "lamp", "type": "point", "color": [1.0, 0.85, 0.7], "intensity": 1200.0}]
    light_nodes = [{"name": "sun", "rotation": direction_quaternion(d), "extensions": {"KHR_lights_punctual": {"light": 0}}},
                   {"name": "lamp", "translation": [0.3, 2.4, -0.6], "extensions": {"KHR_lights_punctual": {"light": 1}}}]
    if not lamp:
        lights, light_nodes = lights[:1], light_nodes[:1]
    target = tuple(exit_c[k] + 0.9 * e[k] for k in range(3))
    eye, look = (target[0] - 1.0, 1.0, target[2] - 1.0), (target[0], 0.4, target[2])
    if view is not None:
        eye, look = view(exit_c, e)
    showcase(path, objects, mats, lights, light_nodes, eye, look, 0.75,
             extensions=["KHR_materials_transmission", "KHR_materials_ior", "KHR_materials_volume",
                         "KHR_materials_dispersion"])
    return d, e


def prism_haze():
    # The prism in haze (frustra-render --fog): no lamp, a wider slit, seen
    # from beside the fan of light between the prism and the wall.
    def beside(exit_c, e):
        mid = tuple(exit_c[k] + 0.7 * e[k] for k in range(3))
        side = normalise((e[2], 0.0, -e[0]))
        return tuple(mid[k] + 1.9 * side[k] + (0.65 if k == 1 else 0.0) for k in range(3)), (mid[0], mid[1] - 0.1, mid[2])
    prism_spectrum("scenes/prism_haze.gltf", lamp=False, slit=0.03, view=beside)


def grid_uv(tris, scale, offset=(0.0, 0.0)):
    """Per-triangle uvs (x, z) * scale + offset for horizontal surfaces."""
    return [tuple(((p[0] + offset[0]) * scale, (p[2] + offset[1]) * scale) for p in t) for t in tris]


def tiles_extra():
    return {"textures": [{"name": "tiles", "source": 0, "sampler": 0}],
            "samplers": [{"magFilter": 9728, "minFilter": 9728, "wrapS": 10497, "wrapT": 10497}],
            "images": [{"uri": "data:image/png;base64," + base64.b64encode(png(TILES)).decode()}]}


# Pool tiles: white and pale blue, 2 x 2 texels.
TILES = [[(235, 240, 240), (120, 175, 215)], [(120, 175, 215), (235, 240, 240)]]


def pool_caustics():
    # Sunlight through a rippled water surface (ior 1.33, a little blue-green
    # attenuation) onto a tiled pool floor. The water is smooth: its normals
    # are the height field's, so the caustic network has no seams.
    half, depth, rim = 1.5, 0.6, 0.85
    n = 60
    def height(x, z):
        return depth + 0.008 * math.sin(9.1 * x + 3.3 * z) + 0.006 * math.sin(-5.2 * x + 11.7 * z + 0.5) + \
            0.005 * math.sin(13.9 * x - 6.1 * z + 2.0) + 0.004 * math.sin(4.0 * x + 15.0 * z + 1.0)
    def normal(x, z):  # the height field's: (-dh/dx, 1, -dh/dz)
        dx = 0.008 * 9.1 * math.cos(9.1 * x + 3.3 * z) - 0.006 * 5.2 * math.cos(-5.2 * x + 11.7 * z + 0.5) + \
            0.005 * 13.9 * math.cos(13.9 * x - 6.1 * z + 2.0) + 0.004 * 4.0 * math.cos(4.0 * x + 15.0 * z + 1.0)
        dz = 0.008 * 3.3 * math.cos(9.1 * x + 3.3 * z) + 0.006 * 11.7 * math.cos(-5.2 * x + 11.7 * z + 0.5) - \
            0.005 * 6.1 * math.cos(13.9 * x - 6.1 * z + 2.0) + 0.004 * 15.0 * math.cos(4.0 * x + 15.0 * z + 1.0)
        return normalise((-dx, 1.0, -dz))
    xs = [-half + 2 * half * i / n for i in range(n + 1)]
    water = []
    for i in range(n):
        for k in range(n):
            p = [(xs[i], height(xs[i], xs[k]), xs[k]), (xs[i], height(xs[i], xs[k + 1]), xs[k + 1]),
                 (xs[i + 1], height(xs[i + 1], xs[k + 1]), xs[k + 1]), (xs[i + 1], height(xs[i + 1], xs[k]), xs[k])]
            water += quad(*p)  # counter-clockwise seen from above: front up, towards the air
    floor = quad((-half, 0, -half), (-half, 0, half), (half, 0, half), (half, 0, -half))
    walls = []
    for a, b_ in [((-half, -half), (half, -half)), ((half, -half), (half, half)), ((half, half), (-half, half)),
                  ((-half, half), (-half, -half))]:
        walls += quad((a[0], 0, a[1]), (b_[0], 0, b_[1]), (b_[0], rim, b_[1]), (a[0], rim, a[1]))
    walls = [(a, c, b_) for a, b_, c in outward(walls, (0.0, rim / 2, 0.0))]  # facing into the pool
    big = 4.0
    deck = quad((-big, rim, -big), (-big, rim, -half), (big, rim, -half), (big, rim, -big)) + \
        quad((-big, rim, half), (-big, rim, big), (big, rim, big), (big, rim, half)) + \
        quad((-big, rim, -half), (-big, rim, half), (-half, rim, half), (-half, rim, -half)) + \
        quad((half, rim, -half), (half, rim, half), (big, rim, half), (big, rim, -half))
    deck = [(a, b_, c) if cross(sub(b_, a), sub(c, a))[1] > 0 else (a, c, b_) for a, b_, c in deck]
    floor = [(a, b_, c) if cross(sub(b_, a), sub(c, a))[1] > 0 else (a, c, b_) for a, b_, c in floor]
    water_normals = [tuple(normal(p[0], p[2]) for p in t) for t in water]
    objects = [("pool_floor", floor, 0, grid_uv(floor, 4.0)), ("pool_walls", walls, 1), ("deck", deck, 2),
               ("water", water, 3, None, water_normals)]
    mats = [diffuse("tiles", (0.9, 0.9, 0.9), texture=0), diffuse("pool_wall", (0.55, 0.75, 0.85)),
            diffuse("stone", (0.7, 0.66, 0.6)), glass("water", 1.33, attenuation=((0.7, 0.9, 0.93), 1.5))]
    sun = normalise((0.3, -1.0, 0.2))
    lights = [{"name": "sun", "type": "directional", "color": [1.0, 0.97, 0.9], "intensity": 1400.0}]
    light_nodes = [{"name": "sun", "rotation": direction_quaternion(sun), "extensions": {"KHR_lights_punctual": {"light": 0}}}]
    showcase("scenes/pool_caustics.gltf", objects, mats, lights, light_nodes, (0.2, 2.3, 2.6), (-0.1, 0.0, -0.2), 0.8,
             extra=tiles_extra(), extensions=["KHR_materials_transmission", "KHR_materials_ior", "KHR_materials_volume"])


def glass_sphere_caustic():
    # The default scene: a smooth glass ball (a tessellated sphere with the
    # sphere's normals at its vertices) over a tiled floor under a spot light.
    # The focused caustic, the shadow around it, and the floor seen through the ball.
    floor = quad((-3, 0, -3), (-3, 0, 3), (3, 0, 3), (3, 0, -3))
    floor = [(a, b_, c) if cross(sub(b_, a), sub(c, a))[1] > 0 else (a, c, b_) for a, b_, c in floor]
    back = quad((-3, 0, -1.5), (3, 0, -1.5), (3, 2.5, -1.5), (-3, 2.5, -1.5))
    back = outward(back, (0.0, 1.0, -5.0))
    centre = (0.0, 0.75, 0.0)
    ball = icosphere(centre, 0.45, 3)
    ball_normals = [tuple(normalise(sub(p, centre)) for p in t) for t in ball]
    objects = [("floor", floor, 0, grid_uv(floor, 2.0)), ("back_wall", back, 1), ("ball", ball, 2, None, ball_normals)]
    mats = [diffuse("tiles", (0.85, 0.85, 0.85), texture=0), diffuse("wall", (0.7, 0.65, 0.6)), glass("crystal", 1.5)]
    spot_pos = (0.35, 2.6, 0.25)
    lights = [{"name": "spot", "type": "spot", "color": [1.0, 0.95, 0.85], "intensity": 9000.0,
               "spot": {"innerConeAngle": 0.35, "outerConeAngle": 0.55}}]
    light_nodes = [{"name": "spot", "translation": list(spot_pos), "rotation": look_at_quaternion(spot_pos, (-0.1, 0, -0.1)),
                    "extensions": {"KHR_lights_punctual": {"light": 0}}}]
    showcase("scenes/default.gltf", objects, mats, lights, light_nodes, (1.1, 1.5, 2.6), (-0.1, 0.35, -0.2),
             0.75, extra=tiles_extra(), extensions=["KHR_materials_transmission", "KHR_materials_ior",
                                                    "KHR_materials_volume"])


def fog_shaft():
    # A hard-edged spot light over a floor, a plate between them: in fog
    # (frustra-render --fog), the cone of light and the plate's shadow shaft.
    # bench/fog_ref.py renders it with Mitsuba 3's volumetric path tracer.
    floor = quad((-3, 0, -3), (-3, 0, 3), (3, 0, 3), (3, 0, -3))
    back = outward(quad((-3, 0, -2), (3, 0, -2), (3, 3, -2), (-3, 3, -2)), (0.0, 1.0, 1.0))
    plate = quad((-0.35, 1.3, -0.25), (-0.35, 1.3, 0.25), (0.25, 1.3, 0.25), (0.25, 1.3, -0.25))
    objects = [("floor", floor, 0), ("back_wall", back, 0), ("plate", plate, 1)]
    mats = [diffuse("plaster", (0.6, 0.6, 0.6)), diffuse("plate", (0.3, 0.3, 0.3), double_sided=True)]
    spot_pos = (0.0, 2.7, 0.0)
    lights = [{"name": "spot", "type": "spot", "color": [1.0, 1.0, 1.0], "intensity": 13660.0,  # 20 W/sr
               "spot": {"innerConeAngle": 0.499, "outerConeAngle": 0.5}}]
    light_nodes = [{"name": "spot", "translation": list(spot_pos), "rotation": direction_quaternion((0.0, -1.0, -0.15)),
                    "extensions": {"KHR_lights_punctual": {"light": 0}}}]
    showcase("scenes/fog_shaft.gltf", objects, mats, lights, light_nodes, (2.6, 1.5, 4.2), (0.0, 1.0, -0.2), 0.75)


def mirror_corridor():
    # Two facing mirrors (reflectance 0.85) with a lamp, a box and a ball
    # between them: the corridor of images ends at the depth cap, booked.
    floor = quad((-1.2, 0, -3), (-1.2, 0, 3), (1.2, 0, 3), (1.2, 0, -3))
    floor = [(a, b_, c) if cross(sub(b_, a), sub(c, a))[1] > 0 else (a, c, b_) for a, b_, c in floor]
    # Wound to face the corridor: away from a point outside each.
    left = outward(quad((-1.0, 0, -3), (-1.0, 0, 3), (-1.0, 2.2, 3), (-1.0, 2.2, -3)), (-5.0, 1.0, 0.0))
    right = outward(quad((1.0, 0, -3), (1.0, 0, 3), (1.0, 2.2, 3), (1.0, 2.2, -3)), (5.0, 1.0, 0.0))
    objects = [("floor", floor, 0, grid_uv(floor, 2.0)), ("mirror_left", left, 1), ("mirror_right", right, 1),
               ("box", box((-0.3, 0.25, -0.4), (0.5, 0.5, 0.5), 0.4), 2), ("ball", icosphere((0.35, 0.3, 0.5), 0.3, 2), 3)]
    mats = [diffuse("tiles", (0.8, 0.8, 0.8), texture=0), mirror("mirror", 0.85), diffuse("red", (0.8, 0.2, 0.15)),
            diffuse("white", (0.85, 0.85, 0.8))]
    lights = [{"name": "lamp", "type": "point", "color": [1.0, 0.9, 0.75], "intensity": 900.0}]
    light_nodes = [{"name": "lamp", "translation": [0.1, 1.8, 0.2], "extensions": {"KHR_lights_punctual": {"light": 0}}}]
    showcase("scenes/mirror_corridor.gltf", objects, mats, lights, light_nodes, (0.6, 1.2, 2.8), (-0.9, 0.5, -0.2), 0.8,
             extra=tiles_extra())


def micro_gobo():
    # A checkerboard of micrometre tiles a micrometre under a lamp throws a
    # checkerboard of metre squares on a floor a million metres across:
    # coordinates from 1e-6 to 1e6 in one scene. The double kernel's rounded
    # determinants get these nearly parallel rays wrong (see README,
    # Robustness); the filtered and exact kernels do not.
    u, n = 1e-6, 3
    tiles = []
    for i in range(-n, n):
        for k in range(-n, n):
            if (i + k) % 2 == 0:
                tiles += quad((i * u, 1 - u, k * u), (i * u, 1 - u, (k + 1) * u),
                              ((i + 1) * u, 1 - u, (k + 1) * u), ((i + 1) * u, 1 - u, k * u))
    big = 1e6
    objects = [("floor", quad((-big, 0, -big), (-big, 0, big), (big, 0, big), (big, 0, -big)), 0),
               ("gobo", tiles, 1)]
    mats = [diffuse("floor", (0.8, 0.8, 0.8)), diffuse("gobo", (0.8, 0.8, 0.8), double_sided=True)]
    lights = [{"name": "lamp", "type": "point", "intensity": 200.0}]
    light_nodes = [{"name": "lamp", "translation": [0.3 * u, 1.0, 0.1 * u],
                    "extensions": {"KHR_lights_punctual": {"light": 0}}}]
    showcase("scenes/micro_gobo.gltf", objects, mats, lights, light_nodes, (0.0, 7.0, 5.0), (0.0, 0.0, 0.0), 0.9)


def debug_mirror_floor():
    # For frustra-debug's tests: a lamp at (0, 1, 0) over a floor, a mirror at
    # x = 1.5 facing it, and a camera straight above the floor point
    # (1, 0, 0.3), which the lamp lights directly and through the mirror (from
    # its image at (3, 1, 0)).
    floor = quad((-2, 0, -2), (-2, 0, 2), (2, 0, 2), (2, 0, -2))
    mirror_quad = outward(quad((1.5, 0, -2), (1.5, 0, 2), (1.5, 2, 2), (1.5, 2, -2)), (5.0, 1.0, 0.0))
    objects = [("floor", floor, 0), ("mirror", mirror_quad, 1)]
    mats = [diffuse("floor", (0.8, 0.8, 0.8)), mirror("mirror", 0.9)]
    lights = [{"name": "lamp", "type": "point", "intensity": 100.0}]
    light_nodes = [{"name": "lamp", "translation": [0.0, 1.0, 0.0], "extensions": {"KHR_lights_punctual": {"light": 0}}}]
    showcase("debug/mirror_floor.gltf", objects, mats, lights, light_nodes, (1.0, 3.0, 0.3 + 1e-3), (1.0, 0.0, 0.3), 0.3)


if __name__ == "__main__":
    shadows_room()
    strip_and_fan()
    hierarchy()
    blender_like()
    smooth()
    materials()
    glb()
    checker()
    prism_spectrum()
    pool_caustics()
    glass_sphere_caustic()
    micro_gobo()
    debug_mirror_floor()
    mirror_corridor()
    fog_shaft()
    prism_haze()
