#!/usr/bin/env python3
"""What checkpoints cost: the same render with and without --checkpoint, timed in the same run.

Usage: bench/checkpoint_overhead.py [--build build] [--scene scenes/cornell-box.json] [--integrator path]
         [--spp 64] [--resolution 512x512] [--every 10] [--threads 2] [--repeat 3]

Renders alternate (without, with, without, ...) and the fastest of each kind counts. Besides the two
render times (neumann's own, from --stats, loading excluded), it prints the time spent writing the
checkpoints as measured inside the render (--stats "checkpoint_seconds"), which does not depend on
how busy the machine is: overhead = checkpoint seconds / render seconds. Standard library only."""
import argparse, json, os, subprocess, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def render(a, out_dir, checkpoint):
    stats = os.path.join(out_dir, "stats.json")
    cmd = [os.path.join(a.build, "neumann"), "render", a.scene, "--integrator", a.integrator, "--spp", str(a.spp),
           "--resolution", a.resolution, "--threads", str(a.threads), "-o", os.path.join(out_dir, "out.pfm"),
           "--stats", stats, "-q"]
    if checkpoint:
        cmd += ["--checkpoint", os.path.join(out_dir, "render.ckpt"), "--checkpoint-every", str(a.every)]
    subprocess.run(cmd, check=True)
    with open(stats) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--scene", default=os.path.join(ROOT, "scenes", "cornell-box.json"))
    ap.add_argument("--integrator", default="path")
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--resolution", default="512x512")
    ap.add_argument("--every", type=float, default=10)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        plain, with_ck = [], []
        for _ in range(a.repeat):
            plain.append(render(a, d, False))
            with_ck.append(render(a, d, True))
        t0 = min(s["seconds"] for s in plain)
        best = min(with_ck, key=lambda s: s["seconds"])
        t1 = best["seconds"]
        own = max(s["checkpoint_seconds"] / s["seconds"] for s in with_ck)
        n = best["checkpoints"]
        ck_size = os.path.getsize(os.path.join(d, "render.ckpt"))
    print(f"{a.integrator} {a.resolution} {a.spp} spp, checkpoint every {a.every:g} s ({ck_size / 1e6:.1f} MB each)")
    print(f"render without checkpoints: {t0:.2f} s; with: {t1:.2f} s ({n} checkpoints); ratio {t1 / t0:.3f}")
    print(f"time spent writing checkpoints, measured inside the render: {own * 100:.2f} % of the render (largest of {a.repeat})")


if __name__ == "__main__":
    main()
