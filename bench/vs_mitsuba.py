#!/usr/bin/env python3
"""frustra against Mitsuba 3's particle tracer, on the same scene, machine and threads.

    bench/vs_mitsuba.py --frustra build/apps/frustra-render --shared ../shared \
        [--scene s2_glass_sphere --scene s3_mirror_shadow --scene s2_smooth_mesh] [--threads 2]
        [--max-seconds 900]

Run by bench/vs_mitsuba.sh, which sets up the venv. For each scene of
../shared/refs (320x240, the L S* D E set-up the references were made with),
and for s2_smooth_mesh, the glass sphere as a smooth 1,280-face mesh (the
sphere's normals at its vertices) whose reference Mitsuba renders here first
(bench/smooth_mesh_ref.py, 20,096 spp, kept in OUT for the next run), with the
option sets GENERATED gives it:

1. frustra renders it (wall time, load included: the median of 3 runs before
   Mitsuba's, one every FRUSTRA_EVERY seconds of Mitsuba's render time between
   its passes, and 3 after, since a shared machine's speed drifts by as much
   as 2x over the minutes Mitsuba takes) and its relative RMSE against the
   reference over the mask is measured (compare.py's figure). The reference is noisy itself (its own RMSE against the exact image,
   sigma_ref, is in its JSON), so frustra's own error is sqrt(rmse^2 - sigma_ref^2).
2. Mitsuba's ptracer (the reference's own integrator and set-up, from
   ../shared/tools/mitsuba_ref.py) renders the same scene in passes of
   --pass-spp samples per pixel; at every doubling of the total its RMSE against
   the same reference is measured, until it is no larger than frustra's (then
   both are equally far from the exact image), and until it is at the
   reference's own noise level (own error sigma_ref, ie sqrt(2) sigma_ref from
   the reference). Its time is the render time summed over the passes (JIT
   compilation and warm-up excluded, which favours Mitsuba). If --max-seconds
   runs out first, the times are extrapolated from the last checkpoint by Monte
   Carlo's law (variance falls as 1 / samples), and the table says so; a target
   passed between two checkpoints is interpolated by the same law (doubling
   would overshoot it, in frustra's favour).

Prints a Markdown table and writes OUT/vs_mitsuba.json.
"""
import argparse
import contextlib
import json
import math
import os
import statistics
import subprocess
import sys
import time

import numpy as np

# frustra's settings, each run on every scene: its defaults (the whole image:
# what the camera sees in mirrors and glass too, which the references leave
# black), and the references' own light paths, L S* D E (nothing seen through
# mirrors and glass), the same work Mitsuba does here.
FRUSTRA_CONFIGS = [
    ("defaults", []),
    ("L S* D E", ["--camera-paths", "direct"]),
]
SCENES = ["s2_glass_sphere", "s3_mirror_shadow", "s2_smooth_mesh"]
# Scenes made here, not read from ../shared/refs, and the option sets frustra
# runs them with (each with each of FRUSTRA_CONFIGS): the smooth ball cut
# twice, and cut twice with ten times the default flux cut-off (the same error
# on this scene with a third fewer beams), and with thirty times it (the
# largest that keeps the reference's light paths at its noise level: culling
# the faint light the ball throws wide, at 1e-5 its error is 0.12).
GENERATED = {"s2_smooth_mesh": [["--max-fragment-subdivision", "2"],
                                ["--max-fragment-subdivision", "2", "--min-flux", "1e-6"],
                                ["--max-fragment-subdivision", "2", "--min-flux", "3e-6"]]}
SMOOTH_REFERENCE_SPP = 20096
# frustra is timed again after this many seconds of Mitsuba's render time.
FRUSTRA_EVERY = 60.0


# Passes use seeds from here: far from the ones the references were made with
# (mitsuba_ref.py counts from 1000), whose samples would correlate with them.
SEED_BASE = 1 << 24


def rel_rmse(img, ref, mask):
    return float(np.sqrt(((img[mask] - ref[mask]) ** 2).mean()) / ref[mask].mean())


def own_error(rmse, sigma_ref):
    """Error against the exact image, from the error against a reference that has its own."""
    return math.sqrt(max(rmse * rmse - sigma_ref * sigma_ref, 0.0))


def run_frustra(binary, gltf, out, threads, extra, runs=3):
    """frustra's wall times of `runs` renders, and its command."""
    cmd = [binary, gltf, "-o", out, "-w", "320", "-t", str(threads), "-q"] + extra
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        run = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if run.returncode != 0:
            sys.exit("vs_mitsuba.py: error: %s failed:\n%s" % (" ".join(cmd), run.stderr))
        times.append(time.perf_counter() - t)
    return times, cmd


def run_mitsuba(mitsuba_ref, gltf, ref, mask, sigma_ref, targets, threads, pass_spp, max_seconds, log, between):
    """Renders until its rmse against the reference is at most each of `targets`;
    returns, per target, the samples and seconds it took (or their extrapolation).
    Calls `between` after every FRUSTRA_EVERY seconds of render time."""
    mi, dr, variant = mitsuba_ref.init_mitsuba()
    dr.set_thread_count(threads)
    desc = mitsuba_ref.lsde_io.load_gltf(gltf)
    scene, _ = mitsuba_ref.build_scene(desc, 320, 240)
    mitsuba_ref.check_camera(scene, desc, 320, 240)
    np.array(mi.render(scene, spp=pass_spp, seed=1))  # JIT compilation and warm-up
    total, spp, seconds, k, last_between = None, 0, 0.0, 0, 0.0
    checkpoint = pass_spp
    rows, reached = [], [None] * len(targets)
    while True:
        t = time.perf_counter()
        img = np.array(mi.render(scene, spp=pass_spp, seed=SEED_BASE + k), np.float64)
        seconds += time.perf_counter() - t
        if seconds - last_between >= FRUSTRA_EVERY:
            between()
            last_between = seconds
        img[~np.isfinite(img)] = 0.0
        total = img * pass_spp if total is None else total + img * pass_spp
        spp += pass_spp
        k += 1
        if spp < checkpoint:
            continue
        checkpoint *= 2
        e = rel_rmse(total / spp, ref, mask)
        rows.append({"spp": spp, "seconds": seconds, "rel_rmse": e})
        log("  mitsuba %7d spp %8.1f s  rel_rmse %.5f (targets %s)" % (
            spp, seconds, e, ", ".join("%.5f" % x for x in targets)))
        for i, target in enumerate(targets):
            if reached[i] is None and e <= target:
                reached[i] = at_target(e, target, sigma_ref, spp, seconds, False)
        if all(reached) or seconds >= max_seconds:
            break
    for i, target in enumerate(targets):
        if reached[i] is None:
            reached[i] = at_target(e, target, sigma_ref, spp, seconds, True)
    return {"variant": variant, "checkpoints": rows, "reached": reached}


def at_target(e, target, sigma_ref, spp, seconds, beyond):
    """Where Mitsuba's rmse meets `target`, from a checkpoint (spp, seconds, rmse e):
    its own variance falls as 1/spp, so the crossing is interpolated between
    checkpoints (the doubling overshoots it) or, beyond the budget, extrapolated."""
    own2, target_own2 = e * e - sigma_ref ** 2, target * target - sigma_ref ** 2
    if own2 <= 0 or target_own2 <= 0:
        return {"spp": spp, "seconds": seconds, "extrapolated": beyond} if not beyond else None
    factor = own2 / target_own2
    return {"spp": round(spp * factor), "seconds": seconds * factor, "extrapolated": beyond,
            "checkpoint_spp": spp, "checkpoint_seconds": seconds}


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
    scenes = args.scene or SCENES
    refs = os.path.join(args.shared, "refs")
    sys.path.insert(0, os.path.join(args.shared, "tools"))
    import compare  # noqa: E402 (the shared tools)
    import mitsuba_ref  # noqa: E402
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import smooth_mesh_ref  # noqa: E402
    os.makedirs(args.out, exist_ok=True)

    def log(msg):
        print(msg, file=sys.stderr, flush=True)

    results = []
    for name in scenes:
        generated = name in GENERATED
        where = args.out if generated else refs
        gltf = os.path.join(where, name + ".gltf")
        if generated and not all(os.path.exists(os.path.join(where, name + ext)) for ext in (".exr", ".json", "_mask.png")):
            log("%s: Mitsuba renders its reference (%d spp)" % (name, SMOOTH_REFERENCE_SPP))
            smooth_mesh_ref.render_reference(3, where, SMOOTH_REFERENCE_SPP)
        for path in (gltf, os.path.join(where, name + ".exr"), os.path.join(where, name + ".json")):
            if not os.path.exists(path):
                sys.exit("vs_mitsuba.py: error: %s: no such file" % path)
        ref = compare.read_exr(os.path.join(where, name + ".exr"))
        mask = compare.read_mask(os.path.join(where, name + "_mask.png"))
        with open(os.path.join(where, name + ".json")) as f:
            sigma_ref = json.load(f)["est_noise_rel_rmse"]
        runs = []
        configs = [(config + (", " + " ".join(options) if options else ""), extra + options)
                   for options in GENERATED.get(name, [[]]) for config, extra in FRUSTRA_CONFIGS]
        for k, (config, extra) in enumerate(configs):
            out = os.path.join(args.out, "%s_frustra_%d.exr" % (name, k))
            log("%s: frustra (%s) %s" % (name, config, " ".join(extra)))
            times, cmd = run_frustra(args.frustra, gltf, out, args.threads, extra)
            e_f = rel_rmse(compare.read_exr(out), ref, mask)
            log("  frustra %.2f s  rel_rmse %.5f (reference noise %.5f)" % (statistics.median(times), e_f, sigma_ref))
            runs.append((config, cmd, times, e_f, out, extra))
        # Mitsuba's targets: frustra's errors, and the reference's own noise level
        # (an image whose own error is sigma_ref is sqrt(2) sigma_ref from the
        # reference), the latter only asked of Mitsuba when frustra is there itself.
        at_noise = math.sqrt(2.0) * sigma_ref
        targets = [run[3] for run in runs]
        if any(e_f <= at_noise for e_f in targets):
            targets.append(at_noise)
        def time_frustra(count):
            for config, _, times, _, out, extra in runs:
                times += run_frustra(args.frustra, gltf, out, args.threads, extra, count)[0]

        with smooth_mesh_ref.smooth_glass_meshes(mitsuba_ref) if generated else contextlib.nullcontext():
            m = run_mitsuba(mitsuba_ref, gltf, ref, mask, sigma_ref, targets, args.threads,
                            args.pass_spp, args.max_seconds, log, lambda: time_frustra(1))
        time_frustra(3)
        for k, (config, cmd, times, e_f, _, _) in enumerate(runs):
            log("%s: frustra (%s): %s s, median %.2f s" % (
                name, config, " ".join("%.2f" % t for t in times), statistics.median(times)))
            runs[k] = (config, cmd, statistics.median(times), e_f)
        noise = m["reached"][len(runs)] if len(targets) > len(runs) else None
        for k, (config, cmd, t_f, e_f) in enumerate(runs):
            same = m["reached"][k]
            results.append({"scene": name, "config": config, "threads": args.threads, "reference_noise": sigma_ref,
                            "frustra": {"command": cmd, "seconds": t_f, "rel_rmse": e_f,
                                        "own_error": own_error(e_f, sigma_ref),
                                        "at_reference_noise": e_f <= at_noise},
                            "mitsuba": {"variant": m["variant"], "checkpoints": m["checkpoints"],
                                        "reached": [same, noise]},
                            "ratio_same_error": same["seconds"] / t_f if same else None,
                            "ratio_at_reference_noise": noise["seconds"] / t_f if noise and e_f <= at_noise else None})
    with open(os.path.join(args.out, "vs_mitsuba.json"), "w") as f:
        json.dump(results, f, indent=1)

    def when(r):
        if not r:
            return "not reached", "-"
        mark = " (extrapolated)" if r["extrapolated"] else ""
        return "%d%s" % (r["spp"], mark), "%.1f s%s" % (r["seconds"], mark)

    print("| scene | frustra | reference noise | frustra: rel_rmse (own error) | frustra time | Mitsuba to the same "
          "error: spp, time | ratio | frustra at the reference's noise level? | Mitsuba to that level | ratio there |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in results:
        f, (same, noise) = r["frustra"], r["mitsuba"]["reached"]
        spp, secs = when(same)
        _, noise_secs = when(noise)
        print("| %s | %s | %.2f%% | %.2f%% (%.2f%%) | %.2f s | %s, %s | %s | %s | %s | %s |" % (
            r["scene"], r["config"], 100 * r["reference_noise"], 100 * f["rel_rmse"], 100 * f["own_error"],
            f["seconds"], spp, secs, "%.0fx" % r["ratio_same_error"] if r["ratio_same_error"] else "-",
            "yes" if f["at_reference_noise"] else "no", noise_secs,
            "%.0fx" % r["ratio_at_reference_noise"] if r["ratio_at_reference_noise"] else "-"))


if __name__ == "__main__":
    main()
