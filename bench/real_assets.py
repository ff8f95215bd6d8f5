#!/usr/bin/env python3
"""The light pass on real assets and dense glass: time, beams and peak memory.

    real_assets.py [--samples DIR] [--models A,B,...] [--width 320] [--threads 2]
                   [--render build/apps/frustra-render] [--work DIR]

Renders, at the defaults (but for --width and --threads), the committed
real-asset suite (data/assets/), the larger Khronos sample models named by
--models from a checkout of the glTF Sample Assets at --samples (as shipped,
textures and all), both with --floor and the default sun and camera
frustra-render adds to a file without them, and dense glass of 200k
triangles (dense_glass.py: a sphere and a cube, whose internal reflections are
the worst case for the beam tree).
Prints one row per scene: triangles, beams split, light pass and camera pass
seconds (frustra-render's own figures), peak resident memory of the render
(the child's own, from wait4), what the budget or the depth cap truncated, and
the ledger's imbalance. The sample models are not in the repository (a few
MB each); without --samples only the committed and generated scenes run.
"""
import argparse
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
DEFAULT_MODELS = "ToyCar,TransmissionRoughnessTest,FlightHelmet,SheenChair,StainedGlassLamp"


def run(render, scene, work, width, threads, extra=()):
    """One render in a child, its image and log in `work`; its figures parsed from its summary lines."""
    out = os.path.join(work, os.path.splitext(os.path.basename(scene))[0] + "_out.exr")
    cmd = [render, scene, "-o", out, "--width", str(width), "--threads", str(threads), "-q", *extra]
    start = time.monotonic()
    with open(out + ".log", "w+") as log:
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=log)
        _, status, usage = os.wait4(proc.pid, 0)  # this child's own peak, not the largest so far
        wall = time.monotonic() - start
        log.seek(0)
        text = log.read()
    peak = usage.ru_maxrss / 1024.0
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        return {"error": text.strip().splitlines()[-1] if text.strip() else f"exit {code}"}
    m = re.search(r"frustra: (\d+) triangles, (\d+) beams split .*light pass ([\d.]+) s, camera pass ([\d.]+) s",
                  text)
    if not m:
        return {"error": "no summary line"}
    row = {"triangles": int(m.group(1)), "beams": int(m.group(2)), "light": float(m.group(3)),
           "camera": float(m.group(4)), "wall": wall, "peak_mib": peak}
    ledger = re.findall(r"^  \S+\s+([-\d.e+]+)\s+([-\d.e+]+)\s+([-\d.e+]+)\s+([-\d.e+]+)\s+([-\d.e+]+)\s+"
                        r"([-\d.e+]+)\s+([-\d.e+]+)$", text, re.M)
    emitted = sum(float(r[0]) for r in ledger)
    truncated = sum(float(r[5]) for r in ledger)
    row["truncated_pct"] = 100.0 * truncated / emitted if emitted > 0 else 0.0
    row["imbalance"] = max((float(r[6]) for r in ledger), default=0.0)
    row["over_budget"] = "beam budget" in text
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--samples", help="a checkout of the glTF Sample Assets (its Models/ folder inside)")
    ap.add_argument("--models", default=DEFAULT_MODELS)
    ap.add_argument("--width", type=int, default=320)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--render", default=os.path.join(ROOT, "build", "apps", "frustra-render"))
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "bench_assets"))
    args = ap.parse_args()
    if not os.access(args.render, os.X_OK):
        sys.exit(f"real_assets: no frustra-render at {args.render} (build first, or give --render)")
    os.makedirs(args.work, exist_ok=True)

    scenes = []
    assets = os.path.join(ROOT, "data", "assets")
    for name in sorted(os.listdir(assets)):
        path = os.path.join(assets, name, name + ".gltf")
        if os.path.exists(path):
            scenes.append((name, path, ("--floor",)))
    if args.samples:
        for name in args.models.split(","):
            src = os.path.join(args.samples, "Models", name, "glTF", name + ".gltf")
            if not os.path.exists(src):
                print(f"real_assets: {src}: not there, skipped", file=sys.stderr)
                continue
            scenes.append((name, src, ("--floor",)))
    for shape in ("sphere", "cube"):
        path = os.path.join(args.work, f"dense_glass_{shape}.gltf")
        subprocess.run([sys.executable, os.path.join(HERE, "dense_glass.py"), "--shape", shape, "--triangles",
                        "200000", path], check=True, capture_output=True)
        scenes.append((f"dense glass {shape} (200k)", path, ()))

    print(f"frustra-render at the defaults, --width {args.width}, --threads {args.threads}\n")
    print("| scene | triangles | beams split | light pass (s) | camera pass (s) | peak RSS (MiB) | truncated | imbalance |")
    print("|---|---|---|---|---|---|---|---|")
    for name, path, extra in scenes:
        r = run(args.render, path, args.work, args.width, args.threads, extra)
        if "error" in r:
            print(f"| {name} | error: {r['error']} | | | | | | |")
            continue
        print(f"| {name} | {r['triangles']:,} | {r['beams']:,} | {r['light']:.2f} | {r['camera']:.2f} | "
              f"{r['peak_mib']:,.0f} | {r['truncated_pct']:.3g}%{' (budget)' if r['over_budget'] else ''} | "
              f"{r['imbalance']:.1e} |", flush=True)


if __name__ == "__main__":
    main()
