#!/usr/bin/env python3
"""frustra's fog against Mitsuba 3's volumetric path tracer, single scattering.

    bench/fog_ref.py OUT_DIR [--frustra BIN] [--scene GLTF] [--fog S,A,G]
                     [--width W] [--spp N] [--frustra-spp N] [--threads N]

The scene (default data/scenes/fog_shaft.gltf: a hard-edged spot light, a
plate casting a shadow shaft, a floor and a wall) is rendered twice: by
frustra-render --fog, and by Mitsuba 3's `volpath`
with max_depth 2, the light paths frustra follows with fog: light -> surface
-> camera and light -> one scattering in the fog -> camera, both attenuated.
The fog fills the box frustra's staging gives it (the triangles, the point and
spot lights and the camera), a homogeneous medium with a Henyey-Greenstein
phase function; the surfaces are diffuse. Prints frustra's relative RMSE and
bias against the reference over the whole image, the reference's own noise
(its two halves' difference), their ratio, and both times. Run it with the
venv bench/vs_mitsuba.sh sets up (build/mitsuba-venv).
"""
import argparse
import base64
import json
import math
import os
import struct
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SHARED = os.environ.get("FRUSTRA_SHARED", os.path.join(ROOT, "..", "shared"))
sys.path.insert(0, os.path.join(SHARED, "tools"))
import lsde_io  # noqa: E402
import mitsuba_ref  # noqa: E402


def quaternion_matrix(q):
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def node_matrix(node):
    m = np.eye(4)
    m[:3, :3] = quaternion_matrix(node.get("rotation", [0, 0, 0, 1]))
    m[:3, 3] = node.get("translation", [0, 0, 0])
    return m


def read_scene(path):
    """The fog scenes' glTF as make_scenes.py writes them: top-level nodes,
    non-indexed float positions in one embedded buffer, diffuse materials."""
    g = json.load(open(path))
    data = base64.b64decode(g["buffers"][0]["uri"].split(",", 1)[1])
    out = {"meshes": [], "spots": [], "camera": None}
    for node in g["nodes"]:
        m = node_matrix(node)
        if "mesh" in node:
            prim = g["meshes"][node["mesh"]]["primitives"][0]
            acc = g["accessors"][prim["attributes"]["POSITION"]]
            view = g["bufferViews"][acc["bufferView"]]
            off = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
            V = np.array(struct.unpack_from("<%df" % (3 * acc["count"]), data, off)).reshape(-1, 3)
            V = (m[:3, :3] @ V.T).T + m[:3, 3]
            mat = g["materials"][prim["material"]]
            out["meshes"].append({"name": node.get("name", "mesh"), "V": V,
                                  "albedo": mat["pbrMetallicRoughness"]["baseColorFactor"][:3],
                                  "two_sided": mat.get("doubleSided", False)})
        light = node.get("extensions", {}).get("KHR_lights_punctual")
        if light is not None:
            L = g["extensions"]["KHR_lights_punctual"]["lights"][light["light"]]
            if L["type"] != "spot":
                raise SystemExit("fog_ref.py: only spot lights are set up")
            out["spots"].append({"position": m[:3, 3], "direction": m[:3, :3] @ [0, 0, -1],
                                 # candela to W/sr at glTF's 683 lm/W, as frustra reads them
                                 "intensity": L["intensity"] / 683.0 * np.array(L.get("color", [1, 1, 1])),
                                 "inner": L["spot"]["innerConeAngle"], "outer": L["spot"]["outerConeAngle"]})
        if "camera" in node:
            c = g["cameras"][node["camera"]]["perspective"]
            out["camera"] = {"to_world": m, "yfov": c["yfov"], "aspect": c["aspectRatio"]}
    return out


def fog_box(scene):
    """frustra's staging box: the triangles, the lights and the camera, with its margin."""
    pts = [m["V"] for m in scene["meshes"]] + [s["position"][None] for s in scene["spots"]]
    pts.append(scene["camera"]["to_world"][:3, 3][None])
    pts = np.concatenate(pts)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    margin = 0.01 * np.linalg.norm(hi - lo)  # staging.h's kFogMargin
    return lo - margin, hi + margin


def write_obj(path, V):
    with open(path, "w") as f:
        for v in V:
            f.write("v %.17g %.17g %.17g\n" % tuple(v))
        for i in range(0, len(V), 3):
            f.write("f %d %d %d\n" % (i + 1, i + 2, i + 3))


def beam_width(spot):
    """Mitsuba's spot falls off linearly in the angle from its beam width to its
    cutoff; frustra's is glTF's, t^2 for t linear in the cosine from the outer
    cone to the inner one, over at least 1e-3 of the cosine (scene.cpp's
    kMinConeCosineGap). A narrow ring of angular width w loses 2/3 w of its
    light in frustra and w'/2 in Mitsuba: w' = 4/3 w gives both spots the same
    flux (the profiles differ within the ring, a few mrad: sub-pixel here)."""
    outer = spot["outer"]
    gap = max(1e-3, math.cos(spot["inner"]) - math.cos(outer))
    return outer - 4.0 / 3.0 * gap / math.sin(outer)


def mitsuba_scene(scene, fog, width, height, out):
    mi, dr, _ = mitsuba_ref.init_mitsuba()
    sigma_s, sigma_a, g = fog
    lo, hi = fog_box(scene)
    cam = scene["camera"]
    M = cam["to_world"] @ np.diag([-1.0, 1.0, -1.0, 1.0])  # glTF's -Z forward, +X right -> Mitsuba's
    d = {"type": "scene",
         "integrator": {"type": "volpath", "max_depth": 2, "hide_emitters": True},
         "fog": {"type": "homogeneous", "sigma_t": sigma_s + sigma_a, "albedo": sigma_s / (sigma_s + sigma_a),
                 "phase": {"type": "hg", "g": g}},
         "sensor": {"type": "perspective", "fov": math.degrees(cam["yfov"]), "fov_axis": "y",
                    "near_clip": 1e-3, "far_clip": 1e3, "to_world": mi.ScalarTransform4f(M.tolist()),
                    "medium": {"type": "ref", "id": "fog"},
                    "film": {"type": "hdrfilm", "width": width, "height": height, "rfilter": {"type": "box"},
                             "pixel_format": "rgb", "sample_border": False},
                    "sampler": {"type": "independent"}},
         "box": {"type": "cube", "bsdf": {"type": "null"}, "interior": {"type": "ref", "id": "fog"},
                 "to_world": mi.ScalarTransform4f().translate(((lo + hi) / 2).tolist()) @
                             mi.ScalarTransform4f().scale(((hi - lo) / 2).tolist())}}
    for k, s in enumerate(scene["spots"]):
        target = s["position"] + s["direction"]
        d["spot%d" % k] = {"type": "spot", "intensity": {"type": "rgb", "value": s["intensity"].tolist()},
                           "cutoff_angle": math.degrees(s["outer"]), "beam_width": math.degrees(beam_width(s)),
                           "to_world": mi.ScalarTransform4f().look_at(origin=s["position"].tolist(),
                                                                      target=target.tolist(), up=[0, 0, 1])}
    for k, m in enumerate(scene["meshes"]):
        path = os.path.join(out, "mesh%d.obj" % k)
        write_obj(path, m["V"])
        bsdf = {"type": "diffuse", "reflectance": {"type": "rgb", "value": list(m["albedo"])}}
        if m["two_sided"]:
            bsdf = {"type": "twosided", "bsdf": bsdf}
        d["mesh%d" % k] = {"type": "obj", "filename": path, "face_normals": True, "bsdf": bsdf,
                           "interior": {"type": "ref", "id": "fog"}, "exterior": {"type": "ref", "id": "fog"}}
    return mi.load_dict(d)


def far_from_lights(scene, width, height, near):
    """The pixels whose centre's ray passes no nearer than `near` to a light:
    close to a point light the light scattered towards the eye grows as 1/h
    (h the ray's distance from it), and a path tracer's estimate of it has
    unbounded variance there (its noise does not fall as 1/sqrt(spp))."""
    cam = scene["camera"]
    py, px = np.mgrid[0:height, 0:width] + 0.5
    o, d = lsde_io.camera_rays({"to_world": cam["to_world"], "yfov": cam["yfov"], "aspect": cam["aspect"]},
                               width, height, px.ravel(), py.ravel())
    keep = np.ones(width * height, bool)
    for s in scene["spots"]:
        w = s["position"] - o
        t = np.maximum((w * d).sum(axis=1) / (d * d).sum(axis=1), 0.0)
        keep &= np.linalg.norm(o + d * t[:, None] - s["position"], axis=1) >= near
    return keep.reshape(height, width)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--frustra", default=os.path.join(ROOT, "build", "apps", "frustra-render"))
    ap.add_argument("--scene", default=os.path.join(ROOT, "data", "scenes", "fog_shaft.gltf"))
    ap.add_argument("--fog", default="0.15,0.05,0.3", help="SIGMA_S,SIGMA_A,G (1/m)")
    ap.add_argument("--width", type=int, default=240)
    ap.add_argument("--spp", type=int, default=8192, help="Mitsuba's samples per pixel")
    ap.add_argument("--frustra-spp", type=int, default=1024,
                    help="frustra's samples per pixel, at edges too: its pixels' integral of the fog's light")
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--near", type=float, default=0.3,
                    help="pixels whose ray passes nearer than this to a light are left out (m)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    fog = tuple(float(x) for x in args.fog.split(","))
    scene = read_scene(args.scene)
    width = args.width
    height = int(round(width / scene["camera"]["aspect"]))

    exr = os.path.join(args.out, "frustra.exr")
    t = time.time()
    subprocess.run([args.frustra, args.scene, "-o", exr, "-w", str(width), "--spp", str(args.frustra_spp),
                    "--edge-spp", str(args.frustra_spp), "--fog", args.fog, "-t", str(args.threads), "-q"],
                   check=True)
    frustra_s = time.time() - t
    img = lsde_io.read_exr(exr).astype(np.float64)

    mi, dr, variant = mitsuba_ref.init_mitsuba()
    ms = mitsuba_scene(scene, fog, width, height, args.out)
    np.array(mi.render(ms, spp=16, seed=1))  # compile
    mean, half_a, half_b, spp, mitsuba_s = mitsuba_ref.render_passes(ms, total_spp=args.spp, pass_spp=256)
    lsde_io.write_exr(os.path.join(args.out, "mitsuba.exr"), mean.astype(np.float32))
    mask = far_from_lights(scene, width, height, args.near)
    rmse, bias = mitsuba_ref.rel_stats(img, mean, mask)
    noise = float(np.sqrt(((half_a - half_b)[mask] ** 2).mean()) / 2 / mean[mask].mean())
    print("fog %s on %s, %dx%d, %d pixels compared (%d pass within %g m of the light)"
          % (args.fog, os.path.basename(args.scene), width, height, mask.sum(), mask.size - mask.sum(), args.near))
    print("  Mitsuba volpath (max_depth 2, %s): %d spp in %.1f s, its own noise %.4f (rel RMSE)"
          % (variant, spp, mitsuba_s, noise))
    print("  frustra (%d spp): %.1f s; against the reference rel RMSE %.4f (%.2fx the reference's noise), "
          "bias %+.3f%%" % (args.frustra_spp, frustra_s, rmse, rmse / noise, 100 * bias))


if __name__ == "__main__":
    main()
