#!/usr/bin/env python3
"""A third opinion on the smooth glass ball: an independent light tracer of the
scene bench/smooth_mesh_ref.py writes (a smooth glass mesh over a flat diffuse
floor, a point light, a camera), whose optics can follow frustra's conventions
or Mitsuba's, to tell a renderer's error from a difference of convention.

    bench/mesh_photons.py SCENE.gltf OUT.exr [--photons 1.6e7] [--no-adjoint]
                          [--wrong-side geometric|absorb] [--compare IMAGE.exr MASK.png]

Photons leave the light uniformly within the cone that holds the mesh; each
is followed through every refraction and internal reflection (up to
--bounces, deterministic Fresnel weights, no Russian roulette) until it leaves
the mesh, and splatted where it meets the floor into the camera's pixel (box
filter) if the camera sees that point. Mitsuba's intersector (float32) only
picks the triangle; the hit point, the interpolated normal, Snell, Fresnel and
the splat are float64 numpy here.

Conventions: with --adjoint (the default) each smooth reflection and
refraction carries Veach's adjoint correction for shading normals
|d.n_s| |out.n_g| / (|out.n_s| |d.n_g|), as frustra and Mitsuba's ptracer do;
--no-adjoint conserves flux. --wrong-side geometric is frustra's rule (a ray
the shading normal would send to the wrong side reflects and refracts about the
geometric normal), absorb is Mitsuba's (the path ends). Only the light through
the mesh is drawn, and only the floor's direct view of it (the camera's view
through the glass is not): compare focal spots, with frustra's
--camera-paths direct. Run it with the venv bench/vs_mitsuba.sh
sets up.
"""
import argparse
import json
import math
import os
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.environ.get("FRUSTRA_SHARED", os.path.join(HERE, "..", "..", "shared"))
sys.path.insert(0, os.path.join(SHARED, "tools"))
import lsde_io  # noqa: E402
import mitsuba_ref  # noqa: E402


def dot(x, y):
    return np.einsum("ij,ij->i", x, y)


def reflect(d, n):
    return d - 2 * dot(d, n)[:, None] * n


def fresnel(cos_i, n1, n2):
    """Unpolarised reflectance, cosine of refraction, total internal reflection."""
    cos_i = np.clip(cos_i, 0, 1)
    eta = n1 / n2
    sin_t2 = eta * eta * (1 - cos_i * cos_i)
    tir = sin_t2 >= 1
    cos_t = np.sqrt(np.maximum(0, 1 - sin_t2))
    with np.errstate(invalid="ignore", divide="ignore"):
        rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t)
        rp = (n2 * cos_i - n1 * cos_t) / (n2 * cos_i + n1 * cos_t)
    return np.where(tir, 1.0, 0.5 * (rs * rs + rp * rp)), cos_t, tir


def refract(d, n, cos_i, cos_t, eta):
    t = d * eta[:, None] + n * (eta * cos_i - cos_t)[:, None]
    return t / np.linalg.norm(t, axis=1)[:, None]


class Mesh:
    """The glass mesh: its triangles, vertex normals, and Mitsuba's scene of it to pick hits."""

    def __init__(self, gltf, mi):
        g = json.load(open(gltf))
        bufs = lsde_io._buffers(g, os.path.dirname(os.path.abspath(gltf)))
        scene = lsde_io.load_gltf(gltf)
        glass = [m for m in scene["meshes"] if m["material"]["kind"] == "glass"]
        floors = [m for m in scene["meshes"] if m["material"]["kind"] == "diffuse"]
        if len(glass) != 1 or len(floors) != 1:
            sys.exit("%s: expected one glass mesh and one diffuse floor" % gltf)
        mesh = [m for m in g["meshes"] if any("NORMAL" in p["attributes"] for p in m["primitives"])]
        if len(mesh) != 1 or len(mesh[0]["primitives"]) != 1:
            sys.exit("%s: expected the glass mesh to be the one primitive with NORMAL" % gltf)
        # The nodes of the scenes smooth_mesh_ref.py writes carry no transforms: normals as stored.
        self.N = lsde_io._accessor(g, bufs, mesh[0]["primitives"][0]["attributes"]["NORMAL"]).astype(np.float64)
        self.N /= np.linalg.norm(self.N, axis=1)[:, None]
        self.V, self.F = glass[0]["V"], glass[0]["F"]
        self.ior = glass[0]["material"]["ior"]
        floor = floors[0]
        if np.ptp(floor["V"][:, 1]) != 0:
            sys.exit("%s: the floor must be level (y constant)" % gltf)
        self.floor_y = floor["V"][0, 1]
        self.floor_lo, self.floor_hi = floor["V"].min(0), floor["V"].max(0)
        self.albedo = float(np.mean(floor["material"]["albedo"]))
        self.light = scene["lights"][0]
        self.camera = scene["camera"]
        P = self.V[self.F]
        self.P0, self.E1, self.E2 = P[:, 0], P[:, 1] - P[:, 0], P[:, 2] - P[:, 0]
        self.NG = np.cross(self.E1, self.E2)
        self.NG /= np.linalg.norm(self.NG, axis=1)[:, None]
        self.obj = os.path.join(tempfile.mkdtemp(), "glass.obj")
        with open(self.obj, "w") as f:
            for v in self.V:
                f.write("v %.17g %.17g %.17g\n" % tuple(v))
            for t in self.F:
                f.write("f %d %d %d\n" % tuple(t + 1))
        self.mi = mi
        self.scene = mi.load_dict({"type": "scene", "glass": {"type": "obj", "filename": self.obj, "face_normals": True}})

    def intersect(self, o, d):
        """Triangle hit (-1: none), distance and barycentrics, in float64 on the triangle Mitsuba picks."""
        n = len(o)
        if n == 0:
            z = np.zeros(0)
            return np.zeros(0, np.int64), z, z, z
        mi = self.mi
        oo = np.ascontiguousarray((o + d * 1e-6).T, dtype=np.float32)
        dd = np.ascontiguousarray(d.T, dtype=np.float32)
        si = self.scene.ray_intersect(mi.Ray3f(mi.Point3f(oo[0], oo[1], oo[2]), mi.Vector3f(dd[0], dd[1], dd[2])))
        prim = np.array(si.prim_index).astype(np.int64)
        tri = np.where(np.array(si.is_valid()) & (prim < len(self.F)), prim, -1)
        k = np.maximum(tri, 0)
        e1, e2 = self.E1[k], self.E2[k]
        p = np.cross(d, e2)
        det = dot(e1, p)
        s = o - self.P0[k]
        q = np.cross(s, e1)
        return tri, dot(e2, q) / det, dot(s, p) / det, dot(d, q) / det

    def shading(self, tri, b1, b2):
        n = ((1 - b1 - b2)[:, None] * self.N[self.F[tri, 0]] + b1[:, None] * self.N[self.F[tri, 1]] +
             b2[:, None] * self.N[self.F[tri, 2]])
        return n / np.linalg.norm(n, axis=1)[:, None]


def trace(mesh, args, image):
    light = mesh.light["position"]
    intensity = float(np.mean(mesh.light["rgb"]))  # W/sr, grey light
    centre = (mesh.V.min(0) + mesh.V.max(0)) / 2
    radius = np.linalg.norm(mesh.V - centre, axis=1).max() * 1.001
    axis = centre - light
    dist = np.linalg.norm(axis)
    axis /= dist
    if radius >= dist:
        sys.exit("the light is inside the mesh's bounding sphere")
    cos_max = math.sqrt(1 - (radius / dist) ** 2)
    omega = 2 * math.pi * (1 - cos_max)
    e1 = np.cross(axis, [1.0, 0, 0] if abs(axis[0]) < 0.9 else [0, 1.0, 0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    H, W = image.shape
    cam = mesh.camera["to_world"]
    eye, rot = cam[:3, 3], cam[:3, :3]
    tan_half = math.tan(mesh.camera["yfov"] / 2)
    aspect = W / H
    pixel_area = (2 * tan_half * aspect / W) * (2 * tan_half / H)  # on the image plane at distance 1

    def splat(x, w):
        v = (x - eye) @ rot
        z = -v[:, 2]
        px = ((v[:, 0] / z) / (tan_half * aspect) + 1) / 2 * W
        py = (1 - (v[:, 1] / z) / tan_half) / 2 * H
        r = np.linalg.norm(x - eye, axis=1)
        tri, t, _, _ = mesh.intersect(x, (eye - x) / r[:, None])
        seen = ((tri < 0) | (t > r)) & (z > 0) & (px >= 0) & (px < W) & (py >= 0) & (py < H)
        # image area per floor area: cos at the floor / r^2 / cos^3 off the camera's axis
        jac = np.abs(eye[1] - x[:, 1]) / r / r**2 / (z / r) ** 3
        np.add.at(image, (py[seen].astype(int), px[seen].astype(int)),
                  mesh.albedo / math.pi * w[seen] * jac[seen] / pixel_area)

    rng = np.random.default_rng(args.seed)
    total, done, start = int(args.photons), 0, time.monotonic()
    while done < total:
        n = min(args.chunk, total - done)
        done += n
        c = 1 - rng.random(n) * (1 - cos_max)
        s = np.sqrt(1 - c * c)
        phi = 2 * math.pi * rng.random(n)
        d = c[:, None] * axis + (s * np.cos(phi))[:, None] * e1 + (s * np.sin(phi))[:, None] * e2
        o = np.broadcast_to(light, d.shape).copy()
        w = np.full(n, intensity * omega / total)
        for _ in range(args.bounces + 2):
            tri, t, b1, b2 = mesh.intersect(o, d)
            down = (tri < 0) & (d[:, 1] < 0)
            x = o[down] + d[down] * ((mesh.floor_y - o[down, 1]) / d[down, 1])[:, None]
            on = np.all((x[:, [0, 2]] >= mesh.floor_lo[[0, 2]]) & (x[:, [0, 2]] <= mesh.floor_hi[[0, 2]]), axis=1)
            splat(x[on], w[down][on])
            hit = tri >= 0
            o, d, w, tri, t, b1, b2 = (a[hit] for a in (o, d, w, tri, t, b1, b2))
            if len(o) == 0:
                break
            x = o + d * t[:, None]
            ns, ng = mesh.shading(tri, b1, b2), mesh.NG[tri]
            entering = dot(d, ng) < 0
            side = np.where(entering, 1.0, -1.0)[:, None]
            n1, n2 = np.where(entering, 1.0, mesh.ior), np.where(entering, mesh.ior, 1.0)
            facing = side * ns
            cos_i = -dot(d, facing)
            r, cos_t, tir = fresnel(cos_i, n1, n2)
            tdir = refract(d, facing, cos_i, cos_t, n1 / n2)
            rdir = reflect(d, facing)
            wrong = ~((dot(d, facing) < 0) & (dot(rdir, side * ng) > 0) & (tir | (dot(tdir, side * ng) < 0)))
            if args.wrong_side == "geometric":  # frustra: the geometric normal's optics instead
                g = (side * ng)[wrong]
                cg = -dot(d[wrong], g)
                rg, ctg, tirg = fresnel(cg, n1[wrong], n2[wrong])
                r[wrong], tir[wrong], facing[wrong] = rg, tirg, g
                tdir[wrong] = refract(d[wrong], g, cg, ctg, (n1 / n2)[wrong])
                rdir[wrong] = reflect(d[wrong], g)
                kill = np.zeros(len(d), bool)
            else:  # Mitsuba: the path ends
                kill = wrong
            wt, wr = np.ones(len(d)), np.ones(len(d))
            if args.adjoint:
                def adjoint(out):
                    with np.errstate(invalid="ignore", divide="ignore"):  # refractions past the critical angle
                        return np.abs(dot(d, facing) * dot(out, ng)) / np.abs(dot(out, facing) * dot(d, ng))
                wt, wr = adjoint(tdir), adjoint(rdir)
            go_t = ~tir & ~kill
            go_r = ~kill
            o = np.concatenate([x[go_t], x[go_r]])
            d = np.concatenate([tdir[go_t], rdir[go_r]])
            w = np.concatenate([(w * (1 - r))[go_t] * wt[go_t], (w * r * wr)[go_r]])
        print("\r%d of %d photons, %.0f s" % (done, total, time.monotonic() - start), end="", file=sys.stderr)
    print(file=sys.stderr)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene")
    ap.add_argument("out")
    ap.add_argument("--photons", type=float, default=1.6e7)
    ap.add_argument("--chunk", type=int, default=500000)
    ap.add_argument("--bounces", type=int, default=4, help="internal reflections followed")
    ap.add_argument("--no-adjoint", dest="adjoint", action="store_false")
    ap.add_argument("--wrong-side", choices=["geometric", "absorb"], default="geometric")
    ap.add_argument("--width", type=int, default=320)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--compare", nargs=2, action="append", default=[], metavar=("IMAGE", "MASK"),
                    help="print how far IMAGE's focal spot is from this one's (see main)")
    args = ap.parse_args()
    mi, _, _ = mitsuba_ref.init_mitsuba()
    mesh = Mesh(args.scene, mi)
    aspect = mesh.camera["aspect"] or 4 / 3
    image = np.zeros((int(round(args.width / aspect)), args.width))
    start = time.monotonic()
    trace(mesh, args, image)
    lsde_io.write_exr(args.out, np.repeat(image[:, :, None], 3, axis=2).astype(np.float32))
    print("%.3g photons in %.0f s -> %s" % (args.photons, time.monotonic() - start, args.out))
    # Only light through the mesh is drawn, so only the focal spot (the pixels
    # of IMAGE over three times its mean over MASK) compares: its share of
    # IMAGE's relative RMSE over MASK, as bench/smooth_mesh_ref.py measures it.
    for other, mask_png in args.compare:
        img = lsde_io.read_exr(other).mean(axis=2)
        mask = lsde_io.read_png_gray(mask_png) > 127
        mean = img[mask].mean()
        spot = mask & (img > 3 * mean)
        err = (img - image)[spot] ** 2
        print("%s: its focal spot (%d pixels) %.4f from this one (relative RMSE over the mask), flux ratio %.4f"
              % (other, spot.sum(), math.sqrt(err.sum() / mask.sum()) / mean, img[spot].sum() / image[spot].sum()))


if __name__ == "__main__":
    main()
