#!/usr/bin/env python3
"""neumann against pbrt-v4 (github.com/mmp/pbrt-v4) on the classic Cornell box, both renderers
timed in the same run. Standard library only.

Usage: bench/peer_pbrt.py --pbrt PATH [--build build] [--methods path,sppm,mlt | mlt=mmlt,...]
         [--spp path=8,sppm=16,mlt=16 | 16] [--max-depth 8] [--threads 2] [--repeat 1]
         [--mlt-bootstrap 100000] [--keep DIR]

pbrt-v4 is not part of this repository: clone github.com/mmp/pbrt-v4 with its submodules
(`git clone --recursive`) outside it and build the `pbrt_exe` target with CMake and
-DPBRT_BUILD_GPU_RENDERER=OFF; pass the resulting `pbrt` executable as --pbrt.

The scene is bench/scenes/pbrt-cornell-box.pbrt for pbrt-v4 and bench/scenes/pbrt-cornell-box.json,
the same scene, for neumann (bench/scenes/README.md). Each method is a pair PBRT=NEUMANN:

  path=path    `Integrator "path" "integer maxdepth" [D]`, `pbrt --spp N`; `neumann --spp N`.
  sppm=sppm    `Integrator "sppm"` with maxdepth D, the same photons per iteration as neumann's
               sppm (its `photons` default, 0 = one per pixel; pbrt-v4's `photonsperiteration`
               default, -1, is also one per pixel) and the same initial radius (neumann's default,
               two pixel widths at the look-at distance; pbrt-v4's default is 1 scene unit, half
               the box); pbrt's --spp is its iteration count, as neumann's --spp is for sppm.
  mlt=pssmlt   `Integrator "mlt"` with maxdepth D, `mutationsperpixel` N and `bootstrapsamples`
               (--mlt-bootstrap, pbrt-v4's default 100000) and `chains` 1000 (its default);
               neumann `--spp N`. Where neumann's integrator declares a parameter named like
               bootstrap..., chains, p_large, small_step or sigma, it gets pbrt-v4's value (large
               step probability 0.3, Gaussian small steps of sigma 0.01). pbrt-v4's mlt is
               multiplexed MLT (one BDPT strategy per mutation, picked by the chain), so
               `mlt=mmlt` is the like-for-like pair where neumann has `mmlt`; `pssmlt` evaluates
               every strategy per mutation.

--methods takes PBRT or PBRT=NEUMANN items (e.g. path,sppm,mlt=mmlt).
The Integrator statement of the .pbrt file is replaced in a per-run copy of it. A pair whose
neumann integrator is not listed by `neumann info --integrators` is skipped with a note. Both
renderers write PFM (pbrt-v4 picks the format from --outfile's extension).

Times are wall clock around each whole process (parsing, building the acceleration structure,
rendering, writing the image), so both include the same work; ratio = pbrt wall / neumann wall
(> 1: neumann is faster). "cpu s" is the processor time of each whole process (user + system, all
threads, from getrusage of the children) and "cpu ratio" their ratio; on a machine shared with
other jobs it moves less than wall clock does. "nm render s" is neumann's own render time from
--stats (wall clock without loading). With --repeat, the renderers alternate and the fastest run
counts, for wall and processor time separately. When --threads is below the processors available,
both renderers are pinned to the first --threads processors. "mean" is the mean luminance of each
image (Rec. 709 weights of linear sRGB) and "mean ratio" neumann's over pbrt's; below the table
the same ratio per colour channel. pbrt-v4 renders spectrally (RGB reflectances and the light's
RGB become spectra, see bench/scenes/README.md), neumann in RGB: the means differ by a few
per cent by construction, more in saturated colours."""
import argparse, json, math, os, re, shutil, subprocess, sys, tempfile, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hdr_images  # noqa: E402
from peer_timing import children_cpu, pinning  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PBRT_SCENE = os.path.join(ROOT, "bench", "scenes", "pbrt-cornell-box.pbrt")
NEUMANN_SCENE = os.path.join(ROOT, "bench", "scenes", "pbrt-cornell-box.json")
# pbrt-v4 integrator -> neumann integrator (the default pair; --methods PBRT=NEUMANN picks another)
PAIRS = {"path": "path", "sppm": "sppm", "mlt": "pssmlt"}
PBRT_DEFAULT_BOOTSTRAP = 100000
PBRT_DEFAULT_CHAINS = 1000
# pbrt-v4's mlt mutations (its defaults): large steps with probability 0.3, small steps Gaussian
# with sigma 0.01; given to neumann's pssmlt under the names it declares, where it has them.
PBRT_MLT_MUTATION = {"p_large": 0.3, "small_step": "gaussian", "sigma": 0.01}
# Integrator "name" followed by any number of "type name" [ values ] parameters.
INTEGRATOR_RE = re.compile(r'^[ \t]*Integrator[ \t]+"[^"]*"(?:\s+"[^"]*"\s*\[[^\]]*\])*', re.M)


def integrator_params(exe):
    """{integrator: {param: default string}} from `neumann info --integrators`."""
    out = subprocess.run([exe, "info", "--integrators"], check=True, capture_output=True, text=True).stdout
    table, current = {}, None
    for line in out.splitlines():
        if not line.strip():
            continue
        if not line[0].isspace():
            current = line.split()[0]
            table[current] = {}
        elif current is not None:
            m = re.match(r"\s+(\w+)\s+\w+\s+default\s+(\"[^\"]*\"|\S+)", line)
            if m:
                table[current][m.group(1)] = m.group(2).strip('"')
    return table


def timed(cmd, preexec=None):
    """(wall seconds, processor seconds of all its threads) of one run of cmd."""
    c0, t0 = children_cpu(), time.perf_counter()
    p = subprocess.run(cmd, preexec_fn=preexec, capture_output=True, text=True)
    wall, cpu = time.perf_counter() - t0, children_cpu() - c0
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stdout}{p.stderr}")
    return wall, cpu


def scene_camera(path):
    """(resolution, auto photon radius) of neumann's scene, as its sppm computes the default radius."""
    with open(path) as f:
        text = f.read()
    # the scene file may carry // comments outside strings (none of its strings holds "//")
    cam = json.loads(re.sub(r"//[^\n]*", "", text))["camera"]
    w, h = cam.get("resolution", [512, 512])
    dist = math.dist(cam["position"], cam["look_at"])
    pixel = 2 * dist * math.tan(math.radians(cam.get("fov", 40)) / 2) / min(w, h)
    return (w, h), 2 * pixel


def pbrt_integrator(method, depth, n, photons, radius, bootstrap, chains):
    if method == "path":
        return f'Integrator "path" "integer maxdepth" [ {depth} ]'
    if method == "sppm":
        return (f'Integrator "sppm" "integer maxdepth" [ {depth} ] "integer photonsperiteration" [ {photons} ] '
                f'"float radius" [ {radius:.9g} ]')
    if method == "mlt":
        return (f'Integrator "mlt" "integer maxdepth" [ {depth} ] "integer mutationsperpixel" [ {n} ] '
                f'"integer bootstrapsamples" [ {bootstrap} ] "integer chains" [ {chains} ]')
    raise ValueError(method)


def write_pbrt_scene(text, integrator, path):
    if len(INTEGRATOR_RE.findall(text)) != 1:
        sys.exit(f"{PBRT_SCENE}: expected exactly one Integrator statement")
    with open(path, "w") as f:
        f.write(INTEGRATOR_RE.sub(lambda _: integrator, text))


def run_pbrt(exe, scene, method, n, threads, preexec, out):
    cmd = [exe, "--nthreads", str(threads), "--outfile", out, "--quiet"]
    if method != "mlt":  # mlt takes its length from mutationsperpixel; it has no pixel sampler
        cmd += ["--spp", str(n)]
    wall, cpu = timed(cmd + [scene], preexec)
    return wall, cpu, cmd + [scene]


def run_neumann(exe, integrator, n, depth, threads, params, preexec, out):
    stats = out + ".json"
    cmd = [exe, "render", NEUMANN_SCENE, "--integrator", integrator, "--spp", str(n), "--max-depth", str(depth),
           "--threads", str(threads), "-o", out, "--stats", stats, "--quiet"]
    for k, v in params:
        cmd += ["--param", f"{k}={v}"]
    wall, cpu = timed(cmd, preexec)
    with open(stats) as f:
        st = json.load(f)
    return wall, cpu, st["seconds"], cmd


def per_method(text, methods):
    """'N' for every method, or 'METHOD=N,METHOD=N'."""
    try:
        if "=" not in text:
            return {m: int(text) for m in methods}
        out = {}
        for item in text.split(","):
            k, v = item.split("=", 1)
            out[k.strip()] = int(v)
        for m in methods:
            if out.get(m, 0) < 1:
                raise ValueError(f"no positive count for '{m}'")
        return out
    except ValueError as e:
        sys.exit(f"--spp {text}: {e}")


def channel_means(rows):
    n = len(rows) * len(rows[0]) // 3
    return [sum(sum(r[c::3]) for r in rows) / n for c in range(3)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n".join(__doc__.splitlines()[1:]))
    ap.add_argument("--pbrt", help="the pbrt-v4 executable (see above for how to build it)")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="neumann build folder")
    ap.add_argument("--methods", default="path,sppm,mlt",
                    help="comma-separated pbrt-v4 methods (" + ", ".join(PAIRS) + "), each optionally "
                         "=NEUMANN_INTEGRATOR, e.g. mlt=mmlt; defaults: "
                         + ", ".join(f"{k}={v}" for k, v in PAIRS.items()))
    ap.add_argument("--spp", default="path=8,sppm=16,mlt=16",
                    help="N for every method, or METHOD=N,...: samples per pixel, iterations (sppm), "
                         "mutations per pixel (mlt)")
    ap.add_argument("--max-depth", type=int, default=8, help="scattering events, both renderers")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=1, help="runs of each renderer, alternating; the fastest counts")
    ap.add_argument("--mlt-bootstrap", type=int, default=PBRT_DEFAULT_BOOTSTRAP,
                    help="pbrt-v4 mlt bootstrapsamples (and neumann's, where pssmlt has such a parameter)")
    ap.add_argument("--keep", default=None, help="folder to keep the images and scene copies in (default: a temporary one)")
    a = ap.parse_args()

    if not a.pbrt or not (os.path.isfile(a.pbrt) and os.access(a.pbrt, os.X_OK)):
        sys.exit(f"pbrt-v4 executable not found ({a.pbrt or 'no --pbrt given'}): clone "
                 "https://github.com/mmp/pbrt-v4 with --recursive outside this repository, build it with "
                 "`cmake -S pbrt-v4 -B pbrt-v4/build -DCMAKE_BUILD_TYPE=Release -DPBRT_BUILD_GPU_RENDERER=OFF && "
                 "cmake --build pbrt-v4/build --target pbrt_exe` and pass --pbrt pbrt-v4/build/pbrt")
    pbrt = os.path.abspath(a.pbrt)
    exe = os.path.join(a.build, "neumann")
    if not os.path.isfile(exe):
        sys.exit(f"neumann not found at {exe} (build it, or pass --build DIR)")

    known = integrator_params(exe)
    methods = []  # (pbrt-v4 method, neumann integrator)
    for item in (x.strip() for x in a.methods.split(",")):
        if not item:
            continue
        m, _, integ = (x.strip() for x in item.partition("="))
        if m not in PAIRS:
            sys.exit(f"--methods: unknown pbrt-v4 method '{m}' (known: {', '.join(PAIRS)})")
        integ = integ or PAIRS[m]
        if integ not in known:
            print(f"note: skipping {m}={integ}: neumann has no '{integ}' integrator "
                  f"(it has {', '.join(sorted(known))})")
            continue
        if (m, integ) not in methods:
            methods.append((m, integ))
    if not methods:
        sys.exit("no method pair left to run")
    spp = per_method(a.spp, sorted({m for m, _ in methods}))

    (w, h), radius = scene_camera(NEUMANN_SCENE)
    with open(PBRT_SCENE) as f:
        pbrt_text = f.read()
    preexec, ncpu = pinning(a.threads)
    work = a.keep or tempfile.mkdtemp(prefix="peer_pbrt.")
    os.makedirs(work, exist_ok=True)
    print(f"pbrt-v4 {pbrt}; neumann {exe}; spp {a.spp}; max depth {a.max_depth}; {a.threads} threads"
          + (f" (both pinned to {a.threads} of {ncpu} processors)" if preexec else "")
          + f"; repeat {a.repeat}; images in {work}")
    print("load average at start: %.2f %.2f %.2f" % os.getloadavg())

    rows, chans = [], []
    for m, integ in methods:
        n = spp[m]
        nm_params = []
        photons, bootstrap, chains = 0, a.mlt_bootstrap, PBRT_DEFAULT_CHAINS
        if m == "sppm":
            ph = int(known[integ].get("photons", "0"))
            photons = ph if ph > 0 else w * h
            nm_params = [("photons", photons), ("radius", f"{radius:.9g}")]
        if m == "mlt":
            for name in known[integ]:
                if "bootstrap" in name:
                    nm_params.append((name, bootstrap))
                elif name in ("chains", "n_chains", "num_chains"):
                    nm_params.append((name, chains))
                elif name in PBRT_MLT_MUTATION:
                    nm_params.append((name, PBRT_MLT_MUTATION[name]))
        pb_scene = os.path.join(work, f"pbrt-cornell-box.{m}-{integ}.pbrt")
        write_pbrt_scene(pbrt_text, pbrt_integrator(m, a.max_depth, n, photons, radius, bootstrap, chains), pb_scene)
        pb_out = os.path.join(work, f"pbrt_{m}-{integ}.pfm")
        nm_out = os.path.join(work, f"neumann_{integ}.pfm")
        pb, nm = [], []
        for _ in range(a.repeat):
            pb.append(run_pbrt(pbrt, pb_scene, m, n, a.threads, preexec, pb_out))
            nm.append(run_neumann(exe, integ, n, a.max_depth, a.threads, nm_params, preexec, nm_out))
        pb_wall, _, pb_cmd = min(pb, key=lambda r: r[0])
        nm_wall, _, nm_render, nm_cmd = min(nm, key=lambda r: r[0])
        pb_cpu, nm_cpu = min(r[1] for r in pb), min(r[1] for r in nm)
        print("  " + " ".join(pb_cmd) + "    # " + INTEGRATOR_RE.search(open(pb_scene).read()).group(0))
        print("  " + " ".join(nm_cmd))
        pb_img, nm_img = hdr_images.read_image(pb_out), hdr_images.read_image(nm_out)
        if pb_img[:2] != nm_img[:2]:
            sys.exit(f"image sizes differ: pbrt {pb_img[:2]}, neumann {nm_img[:2]}")
        pb_mean = hdr_images.mean(hdr_images.luminance_rows(pb_img[2]))
        nm_mean = hdr_images.mean(hdr_images.luminance_rows(nm_img[2]))
        rows.append(f"{m + '/' + integ:<12} {n:>5} {pb_wall:>8.2f} {nm_wall:>9.2f} {pb_wall / nm_wall:>6.2f} "
                    f"{pb_cpu:>10.2f} {nm_cpu:>8.2f} {pb_cpu / nm_cpu:>9.2f} {nm_render:>11.2f} "
                    f"{pb_mean:>9.4f} {nm_mean:>8.4f} {nm_mean / pb_mean:>10.4f}")
        pc, nc = channel_means(pb_img[2]), channel_means(nm_img[2])
        chans.append(f"{m + '/' + integ:<12} " + "  ".join(
            f"{c} {pc[i]:.4f} / {nc[i]:.4f} ({nc[i] / pc[i]:.4f})" for i, c in enumerate("RGB")))
    print("load average at end: %.2f %.2f %.2f" % os.getloadavg())
    print()
    print(f"{'pbrt/neumann':<12} {'n':>5} {'pbrt s':>8} {'neumann s':>9} {'ratio':>6} {'pbrt cpu s':>10} "
          f"{'nm cpu s':>8} {'cpu ratio':>9} {'nm render s':>11} {'pbrt mean':>9} {'nm mean':>8} {'mean ratio':>10}")
    for r in rows:
        print(r)
    print()
    print("channel means, pbrt / neumann (neumann / pbrt):")
    for c in chans:
        print(c)
    if not a.keep:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
