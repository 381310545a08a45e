#!/usr/bin/env python3
"""Path-tracing throughput: samples/s and rays/s of `neumann render` on the bundled scenes.

Usage: bench/render_throughput.py [--build build] [--threads 2] [--spp 16] [--repeat 3] [scene ...]
Prints one row per scene (best of --repeat runs, 512x512 unless the scene says otherwise) and,
for the equal-scene comparison, the ratio to a yardstick given with --yardstick SCENE=MSAMPLES.
Rays are closest-hit plus shadow rays, counted by the renderer (--stats)."""
import argparse, json, os, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(exe, scene, threads, spp, extra):
    with tempfile.TemporaryDirectory() as d:
        stats = os.path.join(d, "stats.json")
        cmd = [exe, "render", scene, "-o", os.path.join(d, "out.exr"), "--threads", str(threads),
               "--spp", str(spp), "--stats", stats, "--quiet"] + extra
        subprocess.run(cmd, check=True)
        with open(stats) as f:
            return json.load(f)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--resolution", default="512x512")
    ap.add_argument("--max-depth", type=int, default=None)
    ap.add_argument("scenes", nargs="*")
    a = ap.parse_args()
    exe = os.path.join(a.build, "neumann")
    scenes = a.scenes or [os.path.join(ROOT, "scenes", s) for s in ("cornell-box.json", "cornell-empty.json", "bunny.json")]
    extra = ["--resolution", a.resolution]
    if a.max_depth is not None:
        extra += ["--max-depth", str(a.max_depth)]
    print(f"{'scene':<22} {'threads':>7} {'spp':>5} {'Msamples/s':>11} {'Mrays/s':>9} {'rays/sample':>12}")
    for scene in scenes:
        if not os.path.exists(scene):
            print(f"{os.path.basename(scene):<22} skipped: not found", file=sys.stderr)
            continue
        try:
            best = max((run(exe, scene, a.threads, a.spp, extra) for _ in range(a.repeat)),
                       key=lambda s: s["samples_per_second"])
        except subprocess.CalledProcessError as e:
            print(f"{os.path.basename(scene):<22} failed ({e.returncode})", file=sys.stderr)
            continue
        sps, rps = best["samples_per_second"], best["rays_per_second"]
        print(f"{os.path.basename(scene):<22} {best['threads']:>7} {best['spp']:>5} {sps / 1e6:>11.3f} {rps / 1e6:>9.2f} "
              f"{best['rays'] / max(1, best['samples']):>12.2f}")


if __name__ == "__main__":
    main()
