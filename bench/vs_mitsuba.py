#!/usr/bin/env python3
"""frustra against Mitsuba 3's particle tracer, on the same scene, machine and threads.

    bench/vs_mitsuba.py --frustra build/apps/frustra-render --shared ../shared \
        [--scene s2_glass_sphere --scene s3_mirror_shadow] [--threads 2] [--max-seconds 900]

Run by bench/vs_mitsuba.sh, which sets up the venv. For each scene of
../shared/refs (320x240, the L S* D E set-up the references were made with):

1. frustra renders it (median wall time of 3 runs, load included) and its
   relative RMSE against the reference over the mask is measured (compare.py's
   figure). The reference is noisy itself (its own RMSE against the exact image,
   sigma_ref, is in its JSON), so frustra's own error is sqrt(rmse^2 - sigma_ref^2).
2. Mitsuba's ptracer (the reference's own integrator and set-up, from
   ../shared/tools/mitsuba_ref.py) renders the same scene in passes of
   --pass-spp samples per pixel; at every doubling of the total its RMSE against
   the same reference is measured, until it is no larger than frustra's: then
   both are equally far from the exact image. Its time is the render time summed
   over the passes (JIT compilation and warm-up excluded, which favours Mitsuba).
   If --max-seconds runs out first, the time is extrapolated from the last
   checkpoint by Monte Carlo's law (variance falls as 1 / samples), and the table
   says so.

Prints a Markdown table and writes OUT/vs_mitsuba.json.
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time

import numpy as np

# frustra's settings per scene: the ones that reach the lowest error soonest
# (see the README's performance section).
FRUSTRA_ARGS = {
    "s2_glass_sphere": ["--spp", "16"],
    "s3_mirror_shadow": ["--spp", "16"],
}


def rel_rmse(img, ref, mask):
    return float(np.sqrt(((img[mask] - ref[mask]) ** 2).mean()) / ref[mask].mean())


def own_error(rmse, sigma_ref):
    """Error against the exact image, from the error against a reference that has its own."""
    return math.sqrt(max(rmse * rmse - sigma_ref * sigma_ref, 0.0))


def run_frustra(binary, gltf, out, threads, extra, runs=3):
    cmd = [binary, gltf, "-o", out, "-w", "320", "-t", str(threads), "-q"] + extra
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        times.append(time.perf_counter() - t)
    return statistics.median(times), cmd


def run_mitsuba(mitsuba_ref, gltf, ref, mask, sigma_ref, target_rmse, threads, pass_spp, max_seconds, log):
    mi, dr, variant = mitsuba_ref.init_mitsuba()
    dr.set_thread_count(threads)
    desc = mitsuba_ref.lsde_io.load_gltf(gltf)
    scene, _ = mitsuba_ref.build_scene(desc, 320, 240)
    mitsuba_ref.check_camera(scene, desc, 320, 240)
    np.array(mi.render(scene, spp=pass_spp, seed=1))  # JIT compilation and warm-up
    total, spp, seconds, k = None, 0, 0.0, 0
    checkpoint = pass_spp
    rows = []
    while True:
        t = time.perf_counter()
        img = np.array(mi.render(scene, spp=pass_spp, seed=100 + k), np.float64)
        seconds += time.perf_counter() - t
        img[~np.isfinite(img)] = 0.0
        total = img * pass_spp if total is None else total + img * pass_spp
        spp += pass_spp
        k += 1
        if spp < checkpoint:
            continue
        checkpoint *= 2
        e = rel_rmse(total / spp, ref, mask)
        rows.append({"spp": spp, "seconds": seconds, "rel_rmse": e})
        log("  mitsuba %7d spp %8.1f s  rel_rmse %.5f (target %.5f)" % (spp, seconds, e, target_rmse))
        if e <= target_rmse:
            return {"variant": variant, "spp": spp, "seconds": seconds, "extrapolated": False,
                    "rel_rmse": e, "checkpoints": rows}
        if seconds >= max_seconds:
            # Its own variance falls as 1/spp: find where its rmse meets the target.
            own2, target_own2 = e * e - sigma_ref ** 2, target_rmse ** 2 - sigma_ref ** 2
            if own2 <= 0 or target_own2 <= 0:
                return {"variant": variant, "spp": None, "seconds": None, "extrapolated": True,
                        "rel_rmse": e, "checkpoints": rows}
            factor = own2 / target_own2
            return {"variant": variant, "spp": round(spp * factor), "seconds": seconds * factor,
                    "extrapolated": True, "rel_rmse": e, "checkpoints": rows}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frustra", required=True, help="the frustra-render binary")
    ap.add_argument("--shared", required=True, help="the team's shared directory (refs/, tools/)")
    ap.add_argument("--scene", action="append", help="reference scene name (repeatable)")
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    ap.add_argument("--pass-spp", type=int, default=256)
    ap.add_argument("--max-seconds", type=float, default=900.0,
                    help="Mitsuba's render time per scene before it is extrapolated")
    ap.add_argument("--out", default="out/vs_mitsuba")
    args = ap.parse_args()
    scenes = args.scene or list(FRUSTRA_ARGS)
    refs = os.path.join(args.shared, "refs")
    sys.path.insert(0, os.path.join(args.shared, "tools"))
    import compare  # noqa: E402 (the shared tools)
    import mitsuba_ref  # noqa: E402
    os.makedirs(args.out, exist_ok=True)

    def log(msg):
        print(msg, file=sys.stderr, flush=True)

    results = []
    for name in scenes:
        gltf = os.path.join(refs, name + ".gltf")
        for path in (gltf, os.path.join(refs, name + ".exr"), os.path.join(refs, name + ".json")):
            if not os.path.exists(path):
                sys.exit("vs_mitsuba.py: error: %s: no such file" % path)
        ref = compare.read_exr(os.path.join(refs, name + ".exr"))
        mask = compare.read_mask(os.path.join(refs, name + "_mask.png"))
        with open(os.path.join(refs, name + ".json")) as f:
            sigma_ref = json.load(f)["est_noise_rel_rmse"]
        out = os.path.join(args.out, name + "_frustra.exr")
        extra = FRUSTRA_ARGS.get(name, [])
        log("%s: frustra %s" % (name, " ".join(extra)))
        t_f, cmd = run_frustra(args.frustra, gltf, out, args.threads, extra)
        e_f = rel_rmse(compare.read_exr(out), ref, mask)
        log("  frustra %.2f s  rel_rmse %.5f (reference noise %.5f)" % (t_f, e_f, sigma_ref))
        m = run_mitsuba(mitsuba_ref, gltf, ref, mask, sigma_ref, e_f, args.threads, args.pass_spp,
                        args.max_seconds, log)
        results.append({"scene": name, "threads": args.threads, "reference_noise": sigma_ref,
                         "frustra": {"command": cmd, "seconds": t_f, "rel_rmse": e_f,
                                     "own_error": own_error(e_f, sigma_ref)},
                         "mitsuba": m,
                         "ratio": m["seconds"] / t_f if m["seconds"] else None})
    with open(os.path.join(args.out, "vs_mitsuba.json"), "w") as f:
        json.dump(results, f, indent=1)

    print("| scene | reference noise | frustra rel_rmse (own error) | frustra time | Mitsuba spp to match | Mitsuba time | ratio |")
    print("|---|---|---|---|---|---|---|")
    for r in results:
        f, m = r["frustra"], r["mitsuba"]
        mark = " (extrapolated)" if m["extrapolated"] else ""
        spp = "%d%s" % (m["spp"], mark) if m["spp"] else "not reached"
        secs = "%.1f s%s" % (m["seconds"], mark) if m["seconds"] else "-"
        ratio = "%.0fx" % r["ratio"] if r["ratio"] else "-"
        print("| %s | %.2f%% | %.2f%% (%.2f%%) | %.2f s | %s | %s | %s |" % (
            r["scene"], 100 * r["reference_noise"], 100 * f["rel_rmse"], 100 * f["own_error"],
            f["seconds"], spp, secs, ratio))


if __name__ == "__main__":
    main()
