#!/usr/bin/env python3
"""Mitsuba 3 reference of the shared glass-sphere scene with the true sphere.

    bench/true_sphere_ref.py OUT_DIR [--spp N] [--scene GLTF] [--mesh NAME]

The shared kit's renderer (../shared/tools/mitsuba_ref.py) with one change: the
mesh named `glass_sphere` (1,280 faces, vertices on a sphere) is replaced by
Mitsuba's analytic sphere through its vertices. A smooth-shaded tessellation
in frustra stands for that sphere, so this is the image it converges to.
Writes OUT_DIR/s2_true_sphere.{exr,json} and its mask. Run it with the venv
bench/vs_mitsuba.sh sets up.
"""
import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.environ.get("FRUSTRA_SHARED", os.path.join(HERE, "..", "..", "shared"))
sys.path.insert(0, os.path.join(SHARED, "tools"))
import mitsuba_ref  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--spp", type=int, default=80384, help="total samples per pixel (the shared reference's)")
    ap.add_argument("--scene", default=os.path.join(SHARED, "refs", "s2_glass_sphere.gltf"))
    ap.add_argument("--mesh", default="glass_sphere")
    args = ap.parse_args()

    plain_mesh = mitsuba_ref.mitsuba_mesh
    replaced = []

    def sphere_or_mesh(name, V, F, bsdf):
        if "_" + args.mesh + "_" not in name + "_":
            return plain_mesh(name, V, F, bsdf)
        V = np.asarray(V, np.float64)
        centre = (V.min(axis=0) + V.max(axis=0)) / 2
        radius = float(np.linalg.norm(V - centre, axis=1).mean())
        replaced.append((centre.tolist(), radius))
        return {"type": "sphere", "center": centre.tolist(), "radius": radius, "bsdf": bsdf}

    mitsuba_ref.mitsuba_mesh = sphere_or_mesh
    sys.argv = [sys.argv[0], args.scene, "--out", args.out, "--spp", str(args.spp)]
    base = os.path.splitext(os.path.basename(args.scene))[0]
    mitsuba_ref.main()
    if not replaced:
        sys.exit(f"true_sphere_ref.py: {args.scene} has no mesh named {args.mesh}")
    print("sphere: centre %s, radius %.6f" % replaced[0])
    for ext in (".exr", ".json", "_mask.png"):
        os.replace(os.path.join(args.out, base + ext), os.path.join(args.out, "s2_true_sphere" + ext))


if __name__ == "__main__":
    main()
