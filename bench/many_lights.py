#!/usr/bin/env python3
"""Many lights on Sponza: lightcuts against the brute-force sum over the same virtual lights (vpl)
and against path tracing at equal time, each against a long path-traced reference. Standard
library only.

Usage: bench/many_lights.py [--build build] [--threads 2] [--resolution 128x85] [--paths 185000]
         [--cuts 0.02:4000,0.02:1000,0.01:4000] [--ref-spp 2048] [--scene scenes/sponza.json]
         [--seed 1] [--out DIR]

vpl and lightcuts render one pass (one set of virtual lights: the VPLs of --paths light paths, the
sun once and the sky split into 256 directions) with the same seed, so they sum the same lights
and differ only by the cut; --cuts lists the (threshold, max_cut) pairs lightcuts runs with, the
first the defaults. path gets the first lightcuts render's time (--time). The reference is path
tracing at --ref-spp with another seed, kept in --out and reused when its settings match. Errors:
relMSE = mean over pixels of (x - ref)^2 / (ref^2 + 1e-2) on the average of the channels."""
import argparse, array, json, os, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_pfm(path):
    with open(path, "rb") as f:
        kind = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        a = array.array("f")
        a.frombytes(f.read())
    if scale > 0:
        a.byteswap()
    assert kind == b"PF" and len(a) == w * h * 3
    return [(a[3 * i] + a[3 * i + 1] + a[3 * i + 2]) / 3 for i in range(w * h)]


def render(args, integrator, out, extra):
    stats = out + ".json"
    cmd = [os.path.join(args.build, "neumann"), "render", args.scene, "--integrator", integrator,
           "--threads", str(args.threads), "--resolution", args.resolution, "-o", out, "--stats", stats,
           "--quiet"] + extra
    subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL)
    with open(stats) as f:
        return read_pfm(out), json.load(f)


def rel_mse(img, ref, eps=1e-2):
    return sum((a - b) ** 2 / (b * b + eps) for a, b in zip(img, ref)) / len(ref)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--resolution", default="128x85")
    ap.add_argument("--paths", type=int, default=185000, help="light paths (Sponza: about 0.55 VPLs each)")
    ap.add_argument("--cuts", default="0.02:4000,0.02:1000,0.01:4000", help="threshold:max_cut pairs")
    ap.add_argument("--ref-spp", type=int, default=2048)
    ap.add_argument("--scene", default=os.path.join(ROOT, "scenes", "sponza.json"))
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default=os.path.join(tempfile.gettempdir(), "neumann-many-lights"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)

    ref_path = os.path.join(args.out, f"ref-{args.resolution}-{args.ref_spp}.pfm")
    if os.path.exists(ref_path) and os.path.exists(ref_path + ".json"):
        ref = read_pfm(ref_path)
        with open(ref_path + ".json") as f:
            ref_stats = json.load(f)
    else:
        print(f"reference: path, {args.ref_spp} spp ...", file=sys.stderr)
        ref, ref_stats = render(args, "path", ref_path, ["--spp", str(args.ref_spp), "--seed", str(args.seed + 1000)])
    pixels = len(ref)

    common = ["--spp", "1", "--seed", str(args.seed), "--param", f"light_paths={args.paths}", "--param", "direct=points"]
    print("vpl (brute force) ...", file=sys.stderr)
    brute, bs = render(args, "vpl", os.path.join(args.out, "vpl.pfm"), common)
    cuts = []
    for pair in args.cuts.split(","):
        threshold, max_cut = pair.split(":")
        print(f"lightcuts {threshold}, {max_cut} ...", file=sys.stderr)
        img, st = render(args, "lightcuts", os.path.join(args.out, f"lightcuts-{threshold}-{max_cut}.pfm"),
                         common + ["--param", f"threshold={threshold}", "--param", f"max_cut={max_cut}"])
        cuts.append((float(threshold), int(max_cut), img, st))
    t_path = cuts[0][3]["seconds"]
    print(f"path, {t_path:.1f} s ...", file=sys.stderr)
    path, ps = render(args, "path", os.path.join(args.out, "path.pfm"),
                      ["--time", f"{t_path:.3f}", "--seed", str(args.seed + 1)])

    def row(name, img, st):
        sr = st.get("shadow_rays_per_pixel")
        sr = f"{sr:,.0f}" if sr is not None else "-"
        return (f"| {name} | {st['spp']} | {st['seconds']:.1f} | {st['rays'] / pixels:,.0f} | {sr} | "
                f"{rel_mse(img, ref):.4f} |")

    lights = bs["virtual_lights_per_pass"]
    print(f"scene {os.path.relpath(args.scene, ROOT)}, {args.resolution}, {args.threads} threads; "
          f"{args.paths:,} light paths: {bs['vpls_per_pass']:,.0f} VPLs, {lights:,.0f} virtual lights in all; "
          f"reference path {ref_stats['spp']} spp ({ref_stats['seconds']:.0f} s)")
    print()
    print("| integrator | spp | seconds | rays per pixel | virtual-light shadow rays per pixel | relMSE vs reference |")
    print("|---|---|---|---|---|---|")
    print(row("vpl (brute force)", brute, bs))
    for threshold, max_cut, img, st in cuts:
        print(row(f"lightcuts {threshold:g}, max_cut {max_cut}", img, st))
    print(row("path (equal time to the first lightcuts)", path, ps))
    print()
    print("| lightcuts | image mean vs brute force | relMSE vs brute force | per-pixel relative difference: median | mean | 90th percentile | pixels within 2 % | shadow rays per receiver | of the lights | of brute force's rays | mean cut | cuts at max_cut | tree builds ms | time vs brute force |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    mean_b = sum(brute) / pixels
    for threshold, max_cut, img, st in cuts:
        rel = sorted(abs(c - b) / b for c, b in zip(img, brute) if b > 1e-3)
        mean_c = sum(img) / pixels
        sr = st["shadow_rays_per_receiver"]
        print(f"| {threshold:g}, {max_cut} | {100 * (mean_c - mean_b) / mean_b:+.2f} % | {rel_mse(img, brute):.5f} | "
              f"{100 * rel[len(rel) // 2]:.2f} % | {100 * sum(rel) / len(rel):.2f} % | {100 * rel[int(0.9 * len(rel))]:.2f} % | "
              f"{100 * sum(1 for r in rel if r <= 0.02) / len(rel):.0f} % | {sr:,.0f} | {100 * sr / lights:.2f} % | "
              f"{100 * sr / bs['shadow_rays_per_receiver']:.1f} % | {st['mean_cut_size']:,.0f} | "
              f"{100 * st['cuts_at_max_cut']:.1f} % | {st['light_tree_build_ms']:,.0f} | "
              f"{bs['seconds'] / st['seconds']:.1f}x faster |")
    print()
    print(f"brute force: {bs['shadow_rays_per_receiver']:,.0f} shadow rays per receiver of {lights:,.0f} lights "
          f"(it traces none toward a light that sends nothing there, such as one facing away); relative "
          f"differences over the pixels above 1e-3")


if __name__ == "__main__":
    main()
