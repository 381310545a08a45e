#!/usr/bin/env python3
"""Distributed rendering on one machine: the same render as 1 rank x 1 thread, 1 rank x 2 threads
and 2 ranks x 1 thread (mpirun -np 2), for the path tracer and a photon integrator (sppm, whose
photon tracing every rank repeats). Prints the render seconds (--stats' "seconds" of rank 0,
loading not counted), the wall seconds of the whole command (mpirun's start and the scene loads
included) and each against 1 rank x 1 thread. Checks that the images are bit-identical.

  python3 bench/mpi_scaling.py --neumann build/neumann [--scene scenes/cornell-box.json]
      [--spp 64] [--resolution 320x240] [--repeat 3]

Standard library only; OpenMPI's mpirun (as root: OMPI_ALLOW_RUN_AS_ROOT is set here).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

CONFIGS = [("1 rank x 1 thread", 1, 1), ("1 rank x 2 threads", 1, 2), ("2 ranks x 1 thread", 2, 1)]


def render(opts, integrator, ranks, threads, out, stats):
    cmd = [opts.neumann, "render", opts.scene, "-q", "--integrator", integrator, "--spp", str(opts.spp),
           "--resolution", opts.resolution, "--seed", "1", "--threads", str(threads), "-o", out, "--stats", stats]
    env = dict(os.environ)
    if ranks > 1:
        cmd = [opts.mpirun, "-np", str(ranks), "--oversubscribe"] + cmd
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    t0 = time.perf_counter()
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.stderr.write(p.stderr)
        raise SystemExit(f"{' '.join(cmd)} failed with code {p.returncode}")
    with open(stats) as f:
        return json.load(f)["seconds"], wall


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--neumann", default="build/neumann")
    ap.add_argument("--mpirun", default=shutil.which("mpirun") or "mpirun")
    ap.add_argument("--scene", default=os.path.join(os.path.dirname(__file__), "..", "scenes", "cornell-box.json"))
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--resolution", default="320x240")
    ap.add_argument("--integrators", default="path,sppm")
    ap.add_argument("--repeat", type=int, default=3, help="runs per configuration; the fastest counts")
    opts = ap.parse_args()
    print(f"{opts.scene} at {opts.resolution}, {opts.spp} spp, {os.cpu_count()} cores; fastest of {opts.repeat}")
    with tempfile.TemporaryDirectory() as tmp:
        for integrator in opts.integrators.split(","):
            rows, images = [], []
            for name, ranks, threads in CONFIGS:
                out = os.path.join(tmp, f"{integrator}_{ranks}_{threads}.pfm")
                runs = [render(opts, integrator, ranks, threads, out, os.path.join(tmp, "stats.json"))
                        for _ in range(opts.repeat)]
                rows.append((name, min(r[0] for r in runs), min(r[1] for r in runs)))
                with open(out, "rb") as f:
                    images.append(f.read())
            base_render, base_wall = rows[0][1], rows[0][2]
            same = all(img == images[0] for img in images)
            print(f"\n{integrator}: images bit-identical: {'yes' if same else 'NO'}")
            print(f"  {'configuration':<20} {'render s':>9} {'speed-up':>9} {'wall s':>8} {'speed-up':>9}")
            for name, render_s, wall_s in rows:
                print(f"  {name:<20} {render_s:9.3f} {base_render / render_s:8.2f}x {wall_s:8.3f} {base_wall / wall_s:8.2f}x")
            if not same:
                raise SystemExit("the images differ")


if __name__ == "__main__":
    main()
