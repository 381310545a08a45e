#!/usr/bin/env python3
"""Light transport at equal time: path, light and bdpt on scenes/caustic.json against a long
reference, reporting the relative MSE (epsilon 1e-2) of each; writes the image triplet (PNG) and
an error-vs-time plot (SVG) to docs/bdpt/. Standard library only.

Usage: bench/transport_caustic.py [--build build] [--threads 2] [--resolution 96x96]
         [--times 2,4,8] [--ref-integrator bdpt] [--ref-time 150] [--max-depth 8]
         [--scene scenes/caustic.json] [--integrators path,light,bdpt] [--name caustic] [--out docs/bdpt]
         [--seeds 1]
The reference is rendered with --ref-integrator for --ref-time seconds and a different seed;
its own relative MSE is estimated from its two halves (two renders of ref-time/2 each). With
--seeds N every point is the mean relMSE of N renders with different seeds (and their range)."""
import argparse, array, json, math, os, struct, subprocess, sys, tempfile, zlib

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
    # PFM rows run bottom to top: flip to top-first.
    rows = [a[(h - 1 - y) * w * 3:(h - y) * w * 3] for y in range(h)]
    return w, h, [v for r in rows for v in r]


def render(exe, scene, integrator, seconds, seed, args, out):
    stats = out + ".json"
    cmd = [exe, "render", scene, "--integrator", integrator, "--time", str(seconds), "--seed", str(seed),
           "--threads", str(args.threads), "--resolution", args.resolution, "--max-depth", str(args.max_depth),
           "-o", out, "--stats", stats, "--quiet"]
    subprocess.run(cmd, check=True)
    with open(stats) as f:
        st = json.load(f)
    return read_pfm(out), st


def rel_mse(img, ref, eps=1e-2):
    s = 0.0
    for a, b in zip(img, ref):
        s += (a - b) ** 2 / (b * b + eps)
    return s / len(ref)


def worst_pixels_share(img, ref, n, eps=1e-2):
    """The share of the relative MSE held by the n pixels with the largest error: near 1 when a few
    pixels (a light seen through glass, a firefly) decide the comparison."""
    per = [sum((img[i + c] - ref[i + c]) ** 2 / (ref[i + c] ** 2 + eps) for c in range(3))
           for i in range(0, len(ref), 3)]
    total = sum(per)
    return sum(sorted(per, reverse=True)[:n]) / total if total > 0 else 0.0


def write_png(path, w, h, rgb, exposure=1.0):
    def tone(v):
        v = max(0.0, v * exposure)
        v = v / (1 + v)  # Reinhard, then sRGB
        v = 12.92 * v if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055
        return max(0, min(255, int(v * 255 + 0.5)))
    raw = bytearray()
    for y in range(h):
        raw.append(0)
        for x in range(w):
            i = (y * w + x) * 3
            raw += bytes((tone(rgb[i]), tone(rgb[i + 1]), tone(rgb[i + 2])))
    def chunk(tag, data):
        c = struct.pack(">I", len(data)) + tag + data
        return c + struct.pack(">I", zlib.crc32(tag + data) & 0xffffffff)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def write_svg(path, series, title):
    W, H, L, B, T, R = 520, 340, 70, 50, 30, 110
    xs = [t for s in series.values() for t, _ in s]
    ys = [e for s in series.values() for _, e in s if e > 0]
    x0, x1 = math.log10(min(xs)) - 0.1, math.log10(max(xs)) + 0.1
    y0, y1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))
    px = lambda t: L + (math.log10(t) - x0) / (x1 - x0) * (W - L - R)
    py = lambda e: H - B - (math.log10(e) - y0) / (y1 - y0) * (H - B - T)
    colours = {"path": "#d62728", "light": "#2ca02c", "bdpt": "#1f77b4", "pssmlt": "#9467bd", "mmlt": "#ff7f0e",
               "erpt": "#8c564b", "sppm": "#17becf", "vcm": "#e377c2"}
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
           f'<rect width="{W}" height="{H}" fill="white"/>',
           f'<text x="{W / 2}" y="18" text-anchor="middle">{title}</text>',
           f'<line x1="{L}" y1="{H - B}" x2="{W - R}" y2="{H - B}" stroke="black"/>',
           f'<line x1="{L}" y1="{T}" x2="{L}" y2="{H - B}" stroke="black"/>',
           f'<text x="{(L + W - R) / 2}" y="{H - 12}" text-anchor="middle">render time (s, log)</text>',
           f'<text x="16" y="{(T + H - B) / 2}" transform="rotate(-90 16 {(T + H - B) / 2})" text-anchor="middle">relative MSE (log)</text>']
    for k in range(int(y0), int(y1) + 1):
        y = py(10 ** k)
        out.append(f'<line x1="{L - 4}" y1="{y}" x2="{W - R}" y2="{y}" stroke="#ddd"/>')
        out.append(f'<text x="{L - 8}" y="{y + 4}" text-anchor="end">1e{k}</text>')
    for t in sorted(set(xs)):
        out.append(f'<text x="{px(t)}" y="{H - B + 16}" text-anchor="middle">{t:g}</text>')
    for i, (name, pts) in enumerate(series.items()):
        c = colours.get(name, "black")
        d = " ".join(f"{px(t):.1f},{py(e):.1f}" for t, e in pts if e > 0)
        out.append(f'<polyline points="{d}" fill="none" stroke="{c}" stroke-width="2"/>')
        for t, e in pts:
            if e > 0:
                out.append(f'<circle cx="{px(t):.1f}" cy="{py(e):.1f}" r="3" fill="{c}"/>')
        out.append(f'<text x="{W - R + 10}" y="{T + 20 + 18 * i}" fill="{c}">{name}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--scene", default=os.path.join(ROOT, "scenes", "caustic.json"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--resolution", default="96x96")
    ap.add_argument("--times", default="2,4,8")
    ap.add_argument("--ref-integrator", default="bdpt")
    ap.add_argument("--ref-time", type=float, default=150)
    ap.add_argument("--max-depth", type=int, default=8)
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "bdpt"))
    ap.add_argument("--integrators", default="path,light,bdpt", help="compared at equal time")
    ap.add_argument("--name", default="caustic", help="prefix of the images and the plot written to --out")
    ap.add_argument("--seeds", type=int, default=1,
                    help="renders per integrator and time, each with its own seed; the relMSE is their mean")
    ap.add_argument("--worst-pixels", type=int, default=10,
                    help="also print the share of each relMSE held by this many worst pixels")
    a = ap.parse_args()
    exe = os.path.join(a.build, "neumann")
    times = [float(t) for t in a.times.split(",")]
    os.makedirs(a.out, exist_ok=True)
    with tempfile.TemporaryDirectory() as d:
        # Reference: two independent halves; their mean is the reference, their difference bounds its error.
        (w, h, r1), s1 = render(exe, a.scene, a.ref_integrator, a.ref_time / 2, 1001, a, os.path.join(d, "r1.pfm"))
        (_, _, r2), s2 = render(exe, a.scene, a.ref_integrator, a.ref_time / 2, 1002, a, os.path.join(d, "r2.pfm"))
        ref = [(x + y) / 2 for x, y in zip(r1, r2)]
        # Var of the mean of two halves = (1/4) E[(r1 - r2)^2], as a relative MSE:
        ref_err = rel_mse(r1, r2) / 4
        print(f"reference: {a.ref_integrator}, {s1['spp'] + s2['spp']} spp in {a.ref_time:g} s, "
              f"{w}x{h}, its own relative MSE ~ {ref_err:.2e}")
        series = {}
        print(f"{'integrator':<10} {'time s':>7} {'spp':>6} {'relMSE':>10} {'worst ' + str(a.worst_pixels) + ' px':>12}")
        for integ in a.integrators.split(","):
            pts = []
            for t in times:
                errs, shares, spps, secs, acc = [], [], [], [], []
                for k in range(a.seeds):
                    (_, _, img), st = render(exe, a.scene, integ, t, 7 + k, a, os.path.join(d, f"{integ}_{t}.pfm"))
                    errs.append(rel_mse(img, ref))
                    shares.append(worst_pixels_share(img, ref, a.worst_pixels))
                    spps.append(st["spp"])
                    secs.append(st["seconds"])
                    # The Metropolis methods' acceptance rates, where --stats has them.
                    acc.append([st.get(f"acceptance_{m}") for m in ("small", "large")])
                    if t == times[-1] and k == 0:
                        write_png(os.path.join(a.out, f"{a.name}_{integ}.png"), w, h, img)
                e = sum(errs) / len(errs)
                pts.append((sum(secs) / len(secs), e))
                spread = f" ({min(errs):.2e}..{max(errs):.2e})" if len(errs) > 1 else ""
                accept = "".join(f"  accept {m} {sum(x[i] for x in acc) / len(acc):.3f}"
                                 for i, m in enumerate(("small", "large")) if acc[0][i] is not None)
                print(f"{integ:<10} {pts[-1][0]:>7.2f} {sum(spps) // len(spps):>6} {e:>10.3e} "
                      f"{100 * sum(shares) / len(shares):>11.0f}%{spread}{accept}")
            series[integ] = pts
        write_png(os.path.join(a.out, f"{a.name}_reference.png"), w, h, ref)
    write_svg(os.path.join(a.out, f"{a.name}_error.svg"), series,
              f"{os.path.basename(a.scene)} {a.resolution}: relative MSE vs time ({a.threads} threads)")
    last = {k: v[-1][1] for k, v in series.items()}
    best = min(last, key=last.get)
    for k in sorted(last):
        print(f"at {times[-1]:g} s: {k} relMSE / {best} relMSE = {last[k] / last[best]:.1f}")


if __name__ == "__main__":
    main()
