#!/usr/bin/env python3
"""Error per sample of the samplers: relative MSE of `neumann render` against a long reference at
equal sample counts, and the resulting equal-error speed-up of each sampler over independent
random numbers (which is what renderers without QMC, e.g. SmallVCM, use).

Usage: bench/sampler_efficiency.py [--build build] [--scene scenes/cornell-empty.json]
                                   [--resolution 128x128] [--spp 4,16,64] [--seeds 4] [--ref-spp 4096]
Relative MSE = mean over pixels and channels of (x - ref)^2 / (ref^2 + 1e-2); the reference uses the
sobol sampler with another seed. Reads and writes PFM (standard library only)."""
import argparse, os, struct, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_pfm(path):
    with open(path, "rb") as f:
        if f.readline().strip() != b"PF":
            raise ValueError("not an RGB PFM: " + path)
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = f.read()
    fmt = ("<" if scale < 0 else ">") + "f" * (w * h * 3)
    return list(struct.unpack(fmt, data[: w * h * 12]))


def render(exe, scene, out, spp, seed, sampler, resolution):
    subprocess.run([exe, "render", scene, "-o", out, "--spp", str(spp), "--seed", str(seed), "--sampler", sampler,
                    "--resolution", resolution, "--quiet"], check=True)
    return read_pfm(out)


def rel_mse(img, ref):
    return sum((a - b) ** 2 / (b * b + 1e-2) for a, b in zip(img, ref)) / len(ref)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--scene", default=os.path.join(ROOT, "scenes", "cornell-empty.json"))
    ap.add_argument("--resolution", default="128x128")
    ap.add_argument("--spp", default="4,16,64")
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--ref-spp", type=int, default=4096)
    a = ap.parse_args()
    exe = os.path.join(a.build, "neumann")
    with tempfile.TemporaryDirectory() as d:
        ref = render(exe, a.scene, os.path.join(d, "ref.pfm"), a.ref_spp, 999, "sobol", a.resolution)
        print(f"scene {os.path.basename(a.scene)} at {a.resolution}, reference {a.ref_spp} spp (sobol, seed 999)")
        print(f"{'spp':>5} {'sampler':>12} {'rel. MSE':>10} {'MSE(independent) / MSE':>24}")
        for spp in map(int, a.spp.split(",")):
            errs = {}
            for sampler in ("independent", "stratified", "sobol"):
                e = [rel_mse(render(exe, a.scene, os.path.join(d, "x.pfm"), spp, s, sampler, a.resolution), ref)
                     for s in range(1, a.seeds + 1)]
                errs[sampler] = sum(e) / len(e)
            for sampler, e in errs.items():
                print(f"{spp:>5} {sampler:>12} {e:>10.3e} {errs['independent'] / e:>24.2f}")


if __name__ == "__main__":
    main()
