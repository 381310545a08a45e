#!/usr/bin/env python3
"""Rays in the renderer against rays in the bare traversal, on the same rays.

Usage: bench/renderer_rays.py [--build build] [--threads 2] [--spp 4] [--resolution 384x384]
                              [--repeat 3] [--every 8] [--integrator path] [scene ...]
For each scene (default: sponza, bunny, dragon, cornell-box from scenes/):
  1. `neumann render SCENE --stats` (best of --repeat): the renderer's rays per second, closest-hit
     plus shadow rays as the renderer counts them, over the whole render (sampling, shading,
     textures, hit reconstruction, light selection and traversal together);
  2. the same render with `--dump-rays PREFIX --dump-rays-every N`: about one ray in N of each kind;
  3. `neumann-bench-renderer-rays SCENE PREFIX`: those rays replayed on the scene's accelerator,
     through Accel::intersect/occluded ("traversal", what neumann-bench-accel times) and through
     Scene::intersect/occluded ("scene queries": spheres, cut-outs and the hit's reconstruction).
The last columns are the renderer's rate over each: 1.0 would mean nothing but traversal costs time.
The sample loses the rays' order (it is sorted by hash), so the replay is less coherent than the
render: if anything it understates the traversal's rate."""
import argparse, json, os, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def render(exe, scene, a, extra):
    with tempfile.TemporaryDirectory() as d:
        stats = os.path.join(d, "stats.json")
        cmd = [exe, "render", scene, "-o", os.path.join(d, "out.pfm"), "--threads", str(a.threads), "--spp", str(a.spp),
               "--resolution", a.resolution, "--stats", stats, "--quiet"] + extra
        if a.integrator:
            cmd += ["--integrator", a.integrator]
        subprocess.run(cmd, check=True)
        with open(stats) as f:
            return json.load(f)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--spp", type=int, default=4)
    ap.add_argument("--resolution", default="384x384")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--every", type=int, default=8)
    ap.add_argument("--integrator", default=None)
    ap.add_argument("scenes", nargs="*")
    a = ap.parse_args()
    exe = os.path.join(a.build, "neumann")
    bench = os.path.join(a.build, "neumann-bench-renderer-rays")
    scenes = a.scenes or [os.path.join(ROOT, "scenes", s) for s in ("sponza.json", "bunny.json", "dragon.json", "cornell-box.json")]
    print(f"{'scene':<18} {'rays':>9} {'renderer':>9} {'traversal':>10} {'scene q.':>9} {'ren/trav':>9} {'ren/scene':>10}"
          f"   (Mrays/s, {a.threads} threads, {a.spp} spp at {a.resolution})")
    for scene in scenes:
        name = os.path.basename(scene)
        if not os.path.exists(scene):
            print(f"{name:<18} skipped: not found", file=sys.stderr)
            continue
        try:
            best = max((render(exe, scene, a, []) for _ in range(a.repeat)), key=lambda s: s["rays_per_second"])
            with tempfile.TemporaryDirectory() as d:
                prefix = os.path.join(d, "rays")
                render(exe, scene, a, ["--dump-rays", prefix, "--dump-rays-every", str(a.every)])
                out = subprocess.run([bench, scene, prefix, "--threads", str(a.threads), "--repeat", str(a.repeat)],
                                     check=True, capture_output=True, text=True).stdout
                rep = json.loads(out)
        except subprocess.CalledProcessError as e:
            print(f"{name:<18} failed ({e.returncode}): {e.stderr or ''}", file=sys.stderr)
            continue
        ren = best["rays_per_second"] * 1e-6
        trav, sq = rep["traversal"]["all"], rep["scene_queries"]["all"]
        n = rep["closest_rays"] + rep["shadow_rays"]
        print(f"{name:<18} {n:>9} {ren:>9.2f} {trav:>10.2f} {sq:>9.2f} {ren / trav:>9.2f} {ren / sq:>10.2f}")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
