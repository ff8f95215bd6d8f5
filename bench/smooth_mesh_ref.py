#!/usr/bin/env python3
"""frustra against Mitsuba 3 on the same smooth mesh: the shared glass-sphere
scene with its sphere tessellated (1,280 faces by default) and the sphere's
normals at its vertices, rendered by both.

    bench/smooth_mesh_ref.py FRUSTRA_RENDER OUT_DIR [--levels 3] [--spp N] [--threads 2]
                             [--frustra-only] [-- FRUSTRA_OPTIONS...]

Mitsuba renders the mesh with the same vertex normals (its shading normals),
so this checks frustra's smooth light pass on the geometry it traces, where
bench/true_sphere_ref.py measures how far the mesh is from the sphere it stands
for. Prints both renderers' times, Mitsuba's own noise, frustra's relative RMSE
and bias against it over the mask, and the time Mitsuba would need to reach
that RMSE as its noise (noise^2 x time is constant for a path tracer). Writes
OUT_DIR/s2_smooth_mesh.{gltf,exr,json,_mask.png}. Run it with the venv
bench/vs_mitsuba.sh sets up.
"""
import argparse
import contextlib
import json
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.environ.get("FRUSTRA_SHARED", os.path.join(HERE, "..", "..", "shared"))
sys.path.insert(0, os.path.join(SHARED, "tools"))
sys.path.insert(0, HERE)
import lsde_io  # noqa: E402
from sphere_convergence import errors, frustra_options, variant  # noqa: E402


@contextlib.contextmanager
def smooth_glass_meshes(mitsuba_ref):
    """Within it, mitsuba_ref builds the glass sphere of the scenes `variant`
    writes as a mesh with the sphere's normals at its vertices (Mitsuba's
    shading normals); yields the list of face counts of the meshes so built."""
    mi, dr, _ = mitsuba_ref.init_mitsuba()
    plain_mesh = mitsuba_ref.mitsuba_mesh
    smoothed = []

    def smooth_mesh(name, V, F, bsdf):
        if "_glass_sphere_" not in name + "_":
            return plain_mesh(name, V, F, bsdf)
        V = np.asarray(V, np.float64)
        centre = (V.min(axis=0) + V.max(axis=0)) / 2
        N = V - centre
        N /= np.linalg.norm(N, axis=1)[:, None]
        props = mi.Properties()
        props["bsdf"] = bsdf
        m = mi.Mesh(name, len(V), len(F), has_vertex_normals=True, has_vertex_texcoords=False, props=props)
        p = mi.traverse(m)
        p["vertex_positions"] = dr.ravel(mi.Point3f(np.ascontiguousarray(V.astype(np.float32).T)))
        p["vertex_normals"] = dr.ravel(mi.Normal3f(np.ascontiguousarray(N.astype(np.float32).T)))
        p["faces"] = dr.ravel(mi.Vector3u(np.ascontiguousarray(np.asarray(F, np.uint32).T)))
        p.update()
        smoothed.append(len(F))
        return m

    mitsuba_ref.mitsuba_mesh = smooth_mesh
    try:
        yield smoothed
    finally:
        mitsuba_ref.mitsuba_mesh = plain_mesh


def render_reference(levels, out, spp):
    """Writes the smooth-mesh scene and Mitsuba's image of it to OUT/s2_smooth_mesh.*;
    returns the scene's path and faces."""
    import mitsuba_ref  # noqa: E402 (the shared tools)
    gltf = os.path.join(out, "s2_smooth_mesh.gltf")
    faces = variant(os.path.join(SHARED, "refs", "s2_glass_sphere.gltf"), levels, True, gltf)
    argv = sys.argv
    sys.argv = [argv[0], gltf, "--out", out, "--spp", str(spp)]
    try:
        with smooth_glass_meshes(mitsuba_ref) as smoothed:
            mitsuba_ref.main()
    finally:
        sys.argv = argv
    if smoothed != [faces]:
        sys.exit("smooth_mesh_ref.py: the glass sphere was not found in Mitsuba's scene")
    return gltf, faces


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("frustra")
    ap.add_argument("out")
    ap.add_argument("--levels", type=int, default=3, help="icosphere subdivisions (3: 1,280 faces)")
    ap.add_argument("--spp", type=int, default=20096, help="Mitsuba's total samples per pixel")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--frustra-only", action="store_true", help="keep OUT_DIR's Mitsuba image, render frustra's")
    own_args, options = frustra_options(sys.argv[1:])
    args = ap.parse_args(own_args)
    os.makedirs(args.out, exist_ok=True)
    if args.frustra_only:
        gltf = os.path.join(args.out, "s2_smooth_mesh.gltf")
        faces = variant(os.path.join(SHARED, "refs", "s2_glass_sphere.gltf"), args.levels, True, gltf)
    else:
        gltf, faces = render_reference(args.levels, args.out, args.spp)
    base = os.path.join(args.out, "s2_smooth_mesh")
    ref = lsde_io.read_exr(base + ".exr")
    mask = lsde_io.read_png_gray(base + "_mask.png") > 127
    meta = json.load(open(base + ".json"))
    noise, mitsuba_s = meta["est_noise_rel_rmse"], meta["render_seconds"]

    exr = os.path.join(args.out, "s2_smooth_mesh_frustra.exr")
    start = time.monotonic()
    subprocess.run([args.frustra, gltf, "-o", exr, "-q", "-w", str(ref.shape[1]), "-t", str(args.threads)] + options,
                   check=True)
    frustra_s = time.monotonic() - start
    rmse, bias, own = errors(lsde_io.read_exr(exr), ref, mask, noise)
    print("%d faces, smooth: Mitsuba %d spp in %.1f s, its own noise %.4f" % (faces, meta["spp"], mitsuba_s, noise))
    print("frustra in %.1f s: rel RMSE %.4f (%.2f x Mitsuba's noise; %.4f with it taken out), bias %+.5f" % (
        frustra_s, rmse, rmse / noise, own, bias))
    if own > 0:
        equal = mitsuba_s * (noise / own) ** 2
        print("Mitsuba to frustra's error as its noise: %.1f s (%.1f x frustra's time)" % (equal, equal / frustra_s))


if __name__ == "__main__":
    main()
