#!/usr/bin/env python3
"""Path-tracing throughput: samples/s and rays/s of `neumann render` on the bundled scenes.

Usage: bench/render_throughput.py [--build build] [--baseline OTHER_BUILD] [--threads 2] [--spp 16]
                                  [--repeat 3] [--integrator path] [scene ...]
Prints one row per scene (best of --repeat runs, 512x512 unless the scene says otherwise). With
--baseline, the same scenes also run with OTHER_BUILD's neumann (a build of an earlier commit),
alternating run by run so that both see the same machine load, and a last column gives the
samples/s of --build over the baseline's: the before/after yardstick of a change.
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
    ap.add_argument("--baseline", default=None, help="build folder of the yardstick neumann")
    ap.add_argument("--integrator", default=None)
    ap.add_argument("scenes", nargs="*")
    a = ap.parse_args()
    exe = os.path.join(a.build, "neumann")
    scenes = a.scenes or [os.path.join(ROOT, "scenes", s) for s in ("cornell-box.json", "cornell-empty.json", "bunny.json")]
    extra = ["--resolution", a.resolution]
    if a.max_depth is not None:
        extra += ["--max-depth", str(a.max_depth)]
    if a.integrator:
        extra += ["--integrator", a.integrator]
    base_exe = os.path.join(a.baseline, "neumann") if a.baseline else None
    print(f"{'scene':<22} {'threads':>7} {'spp':>5} {'Msamples/s':>11} {'Mrays/s':>9} {'rays/sample':>12}"
          + (f" {'base Msamples/s':>16} {'ratio':>6}" if base_exe else ""))
    for scene in scenes:
        if not os.path.exists(scene):
            print(f"{os.path.basename(scene):<22} skipped: not found", file=sys.stderr)
            continue
        runs, base_runs = [], []
        try:
            for _ in range(a.repeat):
                if base_exe:
                    base_runs.append(run(base_exe, scene, a.threads, a.spp, extra))
                runs.append(run(exe, scene, a.threads, a.spp, extra))
        except subprocess.CalledProcessError as e:
            print(f"{os.path.basename(scene):<22} failed ({e.returncode})", file=sys.stderr)
            continue
        best = max(runs, key=lambda s: s["samples_per_second"])
        sps, rps = best["samples_per_second"], best["rays_per_second"]
        row = (f"{os.path.basename(scene):<22} {best['threads']:>7} {best['spp']:>5} {sps / 1e6:>11.3f} {rps / 1e6:>9.2f} "
               f"{best['rays'] / max(1, best['samples']):>12.2f}")
        if base_runs:
            base = max(s["samples_per_second"] for s in base_runs)
            row += f" {base / 1e6:>16.3f} {sps / base:>6.3f}"
        print(row)


if __name__ == "__main__":
    main()
