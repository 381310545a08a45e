#!/usr/bin/env python3
"""Cost growth of the acceleration structures: build time and time per ray from ~1k to ~1M+
triangles (generated bumpy spheres plus the Stanford dragon ladder when the shared scenes are
present), drawn to an SVG with N log N (build) and log N (query) guide lines.

Runs neumann-bench-accel --json once per mesh. Standard library only.

  python3 bench/accel_scaling.py --bench build-accel/neumann-bench-accel \
      --scenes ../shared/scenes --out docs/accel_scaling.svg
"""
import argparse
import json
import math
import os
import subprocess
import sys

GENERATED = [1_000, 4_000, 16_000, 64_000, 256_000, 1_000_000, 2_000_000]
DRAGONS = ["dragon_vrip_res4.ply", "dragon_vrip_res3.ply", "dragon_vrip_res2.ply", "dragon_vrip.ply"]
COLOURS = {"bvh": "#1f77b4", "bvh-sbvh": "#2ca02c", "kdtree": "#d62728", "embree": "#7f7f7f"}


def run(bench, args):
    out = subprocess.run([bench] + args + ["--json"], capture_output=True, text=True)
    if out.returncode != 0:
        sys.stderr.write(out.stderr)
        raise SystemExit(f"{bench} failed with code {out.returncode}")
    return json.loads(out.stdout)


def collect(opts):
    rows = []  # (source, triangles, accel, build_ms, us_per_ray)
    meshes = [("generated", ["--generate", str(n)]) for n in GENERATED]
    dragon_dir = os.path.join(opts.scenes, "dragon")
    meshes += [("dragon", ["--mesh", os.path.join(dragon_dir, d)]) for d in DRAGONS
               if os.path.exists(os.path.join(dragon_dir, d))]
    for source, margs in meshes:
        triangles = 0
        for accel in opts.accels.split(","):
            common = ["--rays", opts.rays, "--threads", str(opts.threads), "--repeat", str(opts.repeat),
                      "--resolution", str(opts.resolution)]
            if accel == "kdtree" and triangles > opts.kd_limit:
                continue
            r = run(opts.bench, margs + ["--accel", accel] + common)
            a = r["accels"][0]
            triangles = r["triangles"]
            mr = a["mrays"][opts.rays]
            rows.append((source, r["triangles"], accel, a["build_ms"], 1.0 / mr if mr > 0 else float("nan")))
            print(f"{source:9s} {r['triangles']:>9d} {accel:8s} build {a['build_ms']:9.1f} ms  "
                  f"{opts.rays} {mr:7.2f} Mrays/s", flush=True)
    return rows


class Plot:
    """One log-log panel drawn by hand."""

    def __init__(self, x0, y0, w, h, xr, yr, title, ylabel):
        self.x0, self.y0, self.w, self.h = x0, y0, w, h
        self.lx = (math.log10(xr[0]), math.log10(xr[1]))
        self.ly = (math.log10(yr[0]), math.log10(yr[1]))
        self.parts = [f'<text x="{x0 + w / 2}" y="{y0 - 12}" text-anchor="middle" font-size="15">{title}</text>',
                      f'<rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="none" stroke="#000"/>',
                      f'<text x="{x0 - 52}" y="{y0 + h / 2}" transform="rotate(-90 {x0 - 52} {y0 + h / 2})" '
                      f'text-anchor="middle" font-size="13">{ylabel}</text>',
                      f'<text x="{x0 + w / 2}" y="{y0 + h + 38}" text-anchor="middle" font-size="13">triangles</text>']
        for e in range(math.ceil(self.lx[0]), math.floor(self.lx[1]) + 1):
            px = self.px(10 ** e)
            self.parts.append(f'<line x1="{px}" y1="{y0}" x2="{px}" y2="{y0 + h}" stroke="#ddd"/>')
            self.parts.append(f'<text x="{px}" y="{y0 + h + 18}" text-anchor="middle" font-size="12">1e{e}</text>')
        for e in range(math.ceil(self.ly[0]), math.floor(self.ly[1]) + 1):
            py = self.py(10 ** e)
            self.parts.append(f'<line x1="{x0}" y1="{py}" x2="{x0 + w}" y2="{py}" stroke="#ddd"/>')
            self.parts.append(f'<text x="{x0 - 6}" y="{py + 4}" text-anchor="end" font-size="12">1e{e}</text>')

    def px(self, x):
        return self.x0 + (math.log10(x) - self.lx[0]) / (self.lx[1] - self.lx[0]) * self.w

    def py(self, y):
        return self.y0 + self.h - (math.log10(y) - self.ly[0]) / (self.ly[1] - self.ly[0]) * self.h

    def line(self, pts, colour, dash="", width=2):
        pts = [(x, y) for x, y in pts if y > 0 and math.isfinite(y)]
        if len(pts) < 2:
            return
        d = " ".join(f"{self.px(x):.1f},{self.py(y):.1f}" for x, y in pts)
        extra = f' stroke-dasharray="{dash}"' if dash else ""
        self.parts.append(f'<polyline points="{d}" fill="none" stroke="{colour}" stroke-width="{width}"{extra}/>')

    def marks(self, pts, colour, square):
        for x, y in pts:
            if y > 0 and math.isfinite(y):
                cx, cy = self.px(x), self.py(y)
                if square:
                    self.parts.append(f'<rect x="{cx - 4}" y="{cy - 4}" width="8" height="8" fill="{colour}"/>')
                else:
                    self.parts.append(f'<circle cx="{cx}" cy="{cy}" r="4" fill="{colour}"/>')


def svg(rows, path, rays, threads):
    accels = sorted({r[2] for r in rows}, key=lambda a: list(COLOURS).index(a) if a in COLOURS else 9)
    ns = [r[1] for r in rows]
    xr = (min(ns) / 1.5, max(ns) * 1.5)

    def yrange(vals):
        vals = [v for v in vals if v > 0 and math.isfinite(v)]
        return (10 ** math.floor(math.log10(min(vals))), 10 ** math.ceil(math.log10(max(vals))))

    build = Plot(90, 50, 420, 320, xr, yrange([r[3] for r in rows]), "build time", "ms")
    query = Plot(620, 50, 420, 320, xr, yrange([r[4] for r in rows]), f"{rays} rays, time per ray", "µs per ray")
    for a in accels:
        for src, square in (("generated", False), ("dragon", True)):
            pts = sorted((r[1], r[3]) for r in rows if r[2] == a and r[0] == src)
            build.line(pts, COLOURS.get(a, "#000"), "" if src == "generated" else "5,3")
            build.marks(pts, COLOURS.get(a, "#000"), square)
            pts = sorted((r[1], r[4]) for r in rows if r[2] == a and r[0] == src)
            query.line(pts, COLOURS.get(a, "#000"), "" if src == "generated" else "5,3")
            query.marks(pts, COLOURS.get(a, "#000"), square)
    # Guides anchored at the BVH's smallest generated mesh: c N log N for builds, c log N for queries.
    anchor = sorted((r for r in rows if r[2] == accels[0] and r[0] == "generated"), key=lambda r: r[1])
    if anchor:
        n0, b0, q0 = anchor[0][1], anchor[0][3], anchor[0][4]
        grid = [xr[0] * (xr[1] / xr[0]) ** (i / 40) for i in range(41)]
        build.line([(n, b0 * n * math.log2(n) / (n0 * math.log2(n0))) for n in grid], "#000", "2,4", 1)
        query.line([(n, q0 * math.log2(n) / math.log2(n0)) for n in grid], "#000", "2,4", 1)
    legend = []
    y = 420
    for a in accels:
        legend.append(f'<line x1="90" y1="{y}" x2="120" y2="{y}" stroke="{COLOURS.get(a, "#000")}" stroke-width="2"/>'
                      f'<text x="126" y="{y + 4}" font-size="13">{a}</text>')
        y += 20
    legend.append(f'<line x1="300" y1="420" x2="330" y2="420" stroke="#000" stroke-dasharray="2,4"/>'
                  f'<text x="336" y="424" font-size="13">guides: N log N (build), log N (query)</text>')
    legend.append('<text x="300" y="444" font-size="13">circles, solid: generated meshes; '
                  'squares, dashed: Stanford dragon ladder</text>')
    legend.append(f'<text x="300" y="464" font-size="13">{threads} thread(s), best of repeats</text>')
    body = "\n".join(build.parts + query.parts + legend)
    with open(path + ".tmp", "w") as f:
        f.write(f'<svg xmlns="http://www.w3.org/2000/svg" width="1080" height="{max(y, 480) + 10}" '
                f'font-family="sans-serif">\n<rect width="100%" height="100%" fill="#fff"/>\n{body}\n</svg>\n')
    os.replace(path + ".tmp", path)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bench", default=os.path.join(here, "..", "build", "neumann-bench-accel"))
    p.add_argument("--scenes", default=os.environ.get("NEU_SCENES_DIR", os.path.join(here, "..", "..", "shared", "scenes")))
    p.add_argument("--out", default=os.path.join(here, "..", "docs", "accel_scaling.svg"))
    p.add_argument("--accels", default="bvh,kdtree")
    p.add_argument("--rays", default="diffuse", choices=["primary", "diffuse", "shadow"])
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--resolution", type=int, default=384)
    p.add_argument("--kd-limit", type=int, default=1_000_000, help="skip kdtree above this many triangles")
    p.add_argument("--json-out", help="also write the measured rows as JSON")
    opts = p.parse_args()
    if not os.path.exists(opts.bench):
        raise SystemExit(f"benchmark not found: {opts.bench} (build the neumann-bench-accel target)")
    rows = collect(opts)
    svg(rows, opts.out, opts.rays, opts.threads)
    if opts.json_out:
        with open(opts.json_out, "w") as f:
            json.dump([dict(zip(("source", "triangles", "accel", "build_ms", "us_per_ray"), r)) for r in rows], f, indent=1)
    print(f"wrote {opts.out}")


if __name__ == "__main__":
    main()
