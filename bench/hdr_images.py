#!/usr/bin/env python3
"""Read linear float images (PFM, flat or run-length encoded Radiance RGBE .hdr) with the standard
library only, and compare two of them.

Usage: bench/hdr_images.py A B [--grid 4]
Prints the mean luminance of each, their ratio B/A, the ratio in each cell of a GRID x GRID split
of the image (row 0 at the top) and the relative MSE of B against A. Both images must have the same
size. Images are lists of rows, top row first, each row a flat list r, g, b, r, g, b, ..."""
import argparse, math, struct, sys


def read_pfm(path):
    with open(path, "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:  # magic, width, height, scale: whitespace-separated
        while data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        fields.append(data[start:pos].decode("ascii"))
    pos += 1  # the single whitespace character after the scale
    magic, w, h, scale = fields[0], int(fields[1]), int(fields[2]), float(fields[3])
    channels = {"PF": 3, "Pf": 1}.get(magic)
    if channels is None:
        raise ValueError(f"{path}: not a PFM file")
    fmt = ("<" if scale < 0 else ">") + "f" * (w * channels)
    stride = 4 * w * channels
    rows = []
    for y in range(h):  # PFM stores the bottom row first
        vals = struct.unpack_from(fmt, data, pos + y * stride)
        if channels == 1:
            vals = [v for v in vals for _ in range(3)]
        rows.append(list(vals))
    rows.reverse()
    return w, h, rows


def _rgbe_row(data, pos, w):
    """One scanline starting at pos; returns (list of (r, g, b, e) bytes flattened, new pos)."""
    if w >= 8 and w < 32768 and data[pos] == 2 and data[pos + 1] == 2 and not data[pos + 2] & 0x80:
        if (data[pos + 2] << 8 | data[pos + 3]) != w:
            raise ValueError("RGBE scanline width mismatch")
        pos += 4
        chans = []
        for _ in range(4):
            out = bytearray()
            while len(out) < w:
                n = data[pos]
                pos += 1
                if n > 128:
                    out += bytes([data[pos]]) * (n - 128)
                    pos += 1
                else:
                    out += data[pos:pos + n]
                    pos += n
            chans.append(out)
        flat = bytearray(4 * w)
        for c in range(4):
            flat[c::4] = chans[c]
        return flat, pos
    return data[pos:pos + 4 * w], pos + 4 * w


def read_hdr(path):
    with open(path, "rb") as f:
        data = f.read()
    pos = 0
    while True:  # header lines up to the empty line
        end = data.index(b"\n", pos)
        line = data[pos:end]
        pos = end + 1
        if line == b"":
            break
        if line.startswith(b"FORMAT=") and line.strip() != b"FORMAT=32-bit_rle_rgbe":
            raise ValueError(f"{path}: unsupported {line.decode()}")
    end = data.index(b"\n", pos)
    res = data[pos:end].split()
    pos = end + 1
    if len(res) != 4 or res[0] != b"-Y" or res[2] != b"+X":
        raise ValueError(f"{path}: unsupported orientation {res}")
    h, w = int(res[1]), int(res[3])
    # (m + 0.5) * 2^(e - 136): the centre of the mantissa's bucket, as writers truncate
    scale = [0.0] + [math.ldexp(1.0, e - 136) for e in range(1, 256)]
    rows = []
    for _ in range(h):
        flat, pos = _rgbe_row(data, pos, w)
        row = [0.0] * (3 * w)
        for x in range(w):
            e = flat[4 * x + 3]
            if e:
                s = scale[e]
                row[3 * x] = (flat[4 * x] + 0.5) * s
                row[3 * x + 1] = (flat[4 * x + 1] + 0.5) * s
                row[3 * x + 2] = (flat[4 * x + 2] + 0.5) * s
        rows.append(row)
    return w, h, rows


def read_image(path):
    low = path.lower()
    if low.endswith(".pfm"):
        return read_pfm(path)
    if low.endswith(".hdr"):
        return read_hdr(path)
    raise ValueError(f"{path}: only .pfm and .hdr are read")


def luminance_rows(rows):
    return [[0.2126 * r[i] + 0.7152 * r[i + 1] + 0.0722 * r[i + 2] for i in range(0, len(r), 3)] for r in rows]


def mean(lum, x0=0, y0=0, x1=None, y1=None):
    y1 = len(lum) if y1 is None else y1
    x1 = len(lum[0]) if x1 is None else x1
    return sum(sum(row[x0:x1]) for row in lum[y0:y1]) / ((x1 - x0) * (y1 - y0))


def grid_means(lum, n):
    h, w = len(lum), len(lum[0])
    return [[mean(lum, w * i // n, h * j // n, w * (i + 1) // n, h * (j + 1) // n) for i in range(n)] for j in range(n)]


def pixel_rel_errors(rows, ref_rows, eps=0.01):
    """per pixel, the mean over its channels of (x - ref)^2 / (ref^2 + eps)."""
    out = []
    for r, q in zip(rows, ref_rows):
        for i in range(0, len(r), 3):
            out.append(sum((r[i + c] - q[i + c]) ** 2 / (q[i + c] * q[i + c] + eps) for c in range(3)) / 3)
    return out


def rel_mse(rows, ref_rows, eps=0.01, trim=0.0):
    """mean over pixels and channels of (x - ref)^2 / (ref^2 + eps); trim > 0 leaves out that
    fraction of the pixels with the largest errors (isolated fireflies) first."""
    errs = pixel_rel_errors(rows, ref_rows, eps)
    if trim > 0:
        errs.sort()
        errs = errs[:len(errs) - int(len(errs) * trim)]
    return sum(errs) / len(errs)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--grid", type=int, default=4)
    a = ap.parse_args()
    wa, ha, ra = read_image(a.a)
    wb, hb, rb = read_image(a.b)
    if (wa, ha) != (wb, hb):
        sys.exit(f"sizes differ: {wa}x{ha} and {wb}x{hb}")
    la, lb = luminance_rows(ra), luminance_rows(rb)
    ma, mb = mean(la), mean(lb)
    print(f"mean luminance  A {ma:.5f}  B {mb:.5f}  B/A {mb / ma:.4f}")
    ga, gb = grid_means(la, a.grid), grid_means(lb, a.grid)
    print(f"B/A in a {a.grid}x{a.grid} grid (top row first; A's mean in brackets):")
    for j in range(a.grid):
        print("  " + "  ".join(f"{gb[j][i] / ga[j][i]:.3f} [{ga[j][i]:.3f}]" if ga[j][i] > 0 else "   -   " for i in range(a.grid)))
    print(f"relative MSE of B against A: {rel_mse(rb, ra):.4g} "
          f"(without the worst 0.1 % of pixels: {rel_mse(rb, ra, trim=0.001):.4g})")


if __name__ == "__main__":
    main()
