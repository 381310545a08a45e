#!/usr/bin/env python3
"""neumann against SmallVCM (github.com/SmallVCM/SmallVCM) on SmallVCM's own Cornell box scenes,
both renderers timed in the same run. Standard library only.

Usage: bench/peer_smallvcm.py --smallvcm PATH [--build build] [--scenes sun,ceiling,point,background]
         [--algorithms pt=path,bpt=bdpt] [--iterations 16 | pt=32,bpt=8] [--threads 2] [--repeat 1]
         [--reference] [--ref-spp 1024 | path=512,bdpt=128] [--ref-dir DIR] [--keep DIR] [--merge-radius 0.0067]
         [--path-rr-depth 1]

Scenes are bench/scenes/smallvcm-NAME.json, each the equivalent of one `smallvcm -s K` scene (see
bench/scenes/README.md). An algorithm pair ALG=INTEGRATOR runs `smallvcm -s K -a ALG -i N` and
`neumann render --integrator INTEGRATOR --spp N`: one SmallVCM iteration traces one sample (one
camera path, and for bpt one light path) per pixel, as one neumann sample per pixel does. N is
--iterations: one number for every pair, or ALG=N per SmallVCM algorithm. Pairs whose neumann
integrator is not in `neumann info --integrators` are skipped with a note.

Times are wall clock around each whole process (loading, rendering and writing the image), so both
include the same work; ratio = SmallVCM wall / neumann wall (> 1: neumann is faster). "cpu s" is
the processor time of each whole process (user + system, all threads) and "cpu ratio" their
ratio: on a machine shared with other jobs it moves less than wall clock does. SmallVCM also
prints its own render time, measured with clock() (processor time of its render loop, summed over
threads): "svcm own s". neumann's render time from --stats ("nm render s") is wall clock without
loading. With --repeat, the fastest of the runs counts, for wall and processor time separately.
SmallVCM always uses one thread per processor it may run on (it ignores OMP_NUM_THREADS); when
--threads is below the processors available, both renderers are pinned to the first --threads
processors so that they get the same number.

--reference renders a long reference per scene with each pair's neumann integrator (--ref-spp
samples per pixel, another seed; the same estimator, so that paths neither renderer's path tracer
finds, such as caustics from a point light, do not count as error) and adds the relative MSE
(epsilon 0.01, over pixels and channels) of both images against it at equal iterations, and
eff = (relMSE x processor time) of SmallVCM over that of neumann: > 1 means neumann reaches a
given error with less work. "eff trim" is the same without the worst 0.1 % of each image's pixels,
so that one firefly does not decide it. The reference's own noise adds to both errors alike and pulls eff towards 1.
SmallVCM's path tracer plays Russian roulette from the first bounce (survival probability: the
largest reflectance component); `path` gets `--param rr_depth=1` (--path-rr-depth), whose
throughput-based roulette then keeps the same expected path length on these scenes (the throughput
is renormalised to a largest component of 1 at each survival), so that both trace the same
estimator's paths. --path-rr-depth 3 is neumann's default.
References are kept in --ref-dir (default: the image folder) and reused when they exist."""
import argparse, json, os, re, shutil, subprocess, sys, tempfile, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hdr_images  # noqa: E402
from peer_timing import children_cpu, pinning  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE_DIR = os.path.join(ROOT, "bench", "scenes")
# neumann scene name -> SmallVCM's -s index (its g_SceneConfigs order)
SCENES = {"sun": 0, "ceiling": 1, "point": 2, "background": 3}
SMALLVCM_ALGORITHMS = ("el", "pt", "lt", "ppm", "bpm", "bpt", "vcm")


def known_integrators(exe):
    out = subprocess.run([exe, "info", "--integrators"], check=True, capture_output=True, text=True).stdout
    return {line.split()[0] for line in out.splitlines() if line and not line[0].isspace()}


def timed(cmd, env=None, preexec=None):
    """(wall seconds, processor seconds of all its threads, stdout) of one run of cmd."""
    c0, t0 = children_cpu(), time.perf_counter()
    p = subprocess.run(cmd, env=env, preexec_fn=preexec, capture_output=True, text=True)
    wall, cpu = time.perf_counter() - t0, children_cpu() - c0
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stdout}{p.stderr}")
    return wall, cpu, p.stdout


def run_smallvcm(exe, scene_id, alg, iterations, threads, preexec, out):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    cmd = [exe, "-s", str(scene_id), "-a", alg, "-i", str(iterations), "-o", out]
    wall, cpu, stdout = timed(cmd, env, preexec)
    m = re.search(r"done in ([0-9.]+) s", stdout)
    return wall, cpu, (float(m.group(1)) if m else None), cmd


# neumann's integrators that merge, and take SmallVCM's merging radius through --merge-radius.
MERGING = ("vcm", "bpm", "sppm", "ppm")
MERGE_RADIUS = None  # set from --merge-radius
PATH_RR_DEPTH = None  # set from --path-rr-depth


def run_neumann(exe, scene, integrator, spp, threads, preexec, out, seed=None):
    stats = out + ".json"
    cmd = [exe, "render", scene, "--integrator", integrator, "--spp", str(spp), "--threads", str(threads),
           "-o", out, "--stats", stats, "--quiet"]
    if MERGE_RADIUS is not None and integrator in MERGING:
        cmd += ["--param", f"radius={MERGE_RADIUS}"]
    if PATH_RR_DEPTH is not None and integrator == "path":
        cmd += ["--param", f"rr_depth={PATH_RR_DEPTH}"]
    if seed is not None:
        cmd += ["--seed", str(seed)]
    wall, cpu, _ = timed(cmd, None, preexec)
    with open(stats) as f:
        st = json.load(f)
    return wall, cpu, st["seconds"], cmd


def per_key(text, keys, option):
    """'N' for every key, or 'KEY=N,KEY=N'."""
    try:
        if "=" not in text:
            return {k: int(text) for k in keys}
        out = {}
        for item in text.split(","):
            k, v = item.split("=", 1)
            out[k.strip()] = int(v)
        for k in keys:
            if out.get(k, 0) < 1:
                raise ValueError(f"no positive count for '{k}'")
        return out
    except ValueError as e:
        sys.exit(f"{option} {text}: {e}")


def fmt(x, spec):
    return "-" if x is None else format(x, spec)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n".join(__doc__.splitlines()[1:]))
    ap.add_argument("--smallvcm", help="the SmallVCM binary (g++ -O3 -fopenmp src/smallvcm.cxx -o smallvcm)")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="neumann build folder")
    ap.add_argument("--scenes", default=",".join(SCENES), help="comma-separated: " + ", ".join(SCENES))
    ap.add_argument("--algorithms", default="pt=path,bpt=bdpt",
                    help="comma-separated SMALLVCM_ALG=NEUMANN_INTEGRATOR pairs, e.g. pt=path,bpt=bdpt,ppm=sppm")
    ap.add_argument("--iterations", default="16", help="N for every pair, or ALG=N,... per SmallVCM algorithm")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=1, help="runs of each renderer, alternating; the fastest counts")
    ap.add_argument("--reference", action="store_true", help="also relative MSE against a long neumann bdpt render")
    ap.add_argument("--ref-spp", default="1024", help="N for every integrator, or INTEGRATOR=N,...")
    ap.add_argument("--ref-dir", default=None, help="folder for the references; existing ones are reused")
    ap.add_argument("--keep", default=None, help="folder to keep the images in (default: a temporary one)")
    ap.add_argument("--merge-radius", type=float, default=0.0067,
                    help="merging radius given to neumann's vcm, bpm, sppm and ppm: SmallVCM's default, 0.003 "
                         "times its scene radius (2.22 for these boxes); 0 = neumann's own default")
    ap.add_argument("--path-rr-depth", type=int, default=1,
                    help="rr_depth given to neumann's path: 1 (the default) starts Russian roulette at the first "
                         "bounce as SmallVCM's pt does; 3 is neumann's own default")
    a = ap.parse_args()
    global MERGE_RADIUS, PATH_RR_DEPTH
    MERGE_RADIUS = a.merge_radius if a.merge_radius > 0 else None
    PATH_RR_DEPTH = a.path_rr_depth

    if not a.smallvcm or not (os.path.isfile(a.smallvcm) and os.access(a.smallvcm, os.X_OK)):
        sys.exit(f"SmallVCM binary not found ({a.smallvcm or 'no --smallvcm given'}): clone "
                 "https://github.com/SmallVCM/SmallVCM outside this repository, build it with "
                 "`g++ -O3 -fopenmp src/smallvcm.cxx -o smallvcm` and pass --smallvcm PATH/smallvcm")
    svcm = os.path.abspath(a.smallvcm)
    exe = os.path.join(a.build, "neumann")
    if not os.path.isfile(exe):
        sys.exit(f"neumann not found at {exe} (build it, or pass --build DIR)")

    scenes = [s.strip() for s in a.scenes.split(",") if s.strip()]
    for s in scenes:
        if s not in SCENES:
            sys.exit(f"unknown scene '{s}' (known: {', '.join(SCENES)})")
    known = known_integrators(exe)
    pairs = []
    for item in a.algorithms.split(","):
        if not item.strip():
            continue
        if "=" not in item:
            sys.exit(f"--algorithms: '{item}' is not SMALLVCM_ALG=NEUMANN_INTEGRATOR")
        alg, integ = (x.strip() for x in item.split("=", 1))
        if alg not in SMALLVCM_ALGORITHMS:
            sys.exit(f"--algorithms: SmallVCM has no algorithm '{alg}' (it has {', '.join(SMALLVCM_ALGORITHMS)})")
        if integ not in known:
            print(f"note: skipping {alg}={integ}: neumann has no '{integ}' integrator "
                  f"(it has {', '.join(sorted(known))})")
            continue
        pairs.append((alg, integ))
    if not pairs:
        sys.exit("no algorithm pair left to run")
    iterations = per_key(a.iterations, [alg for alg, _ in pairs], "--iterations")
    ref_spp = per_key(a.ref_spp, [integ for _, integ in pairs], "--ref-spp") if a.reference else {}

    preexec, ncpu = pinning(a.threads)
    work = a.keep or tempfile.mkdtemp(prefix="peer_smallvcm.")
    os.makedirs(work, exist_ok=True)
    print(f"SmallVCM {svcm}; neumann {exe}; iterations {a.iterations}; {a.threads} threads"
          + (f" (both pinned to {a.threads} of {ncpu} processors)" if preexec else "")
          + f"; images in {work}")
    print("load average at start: %.2f %.2f %.2f" % os.getloadavg())

    refs = {}
    if a.reference:
        ref_dir = a.ref_dir or work
        os.makedirs(ref_dir, exist_ok=True)
        for s in scenes:
            for integ in sorted({integ for _, integ in pairs}):
                out = os.path.join(ref_dir, f"ref_{s}_{integ}_{ref_spp[integ]}spp.pfm")
                if os.path.exists(out):
                    print(f"reference {s} {integ}: reusing {out}")
                else:
                    wall, _, _, cmd = run_neumann(exe, os.path.join(SCENE_DIR, f"smallvcm-{s}.json"), integ,
                                               ref_spp[integ], a.threads, preexec, out, seed=987654321)
                    print(f"reference {s} {integ}: {' '.join(cmd)} ({wall:.1f} s)")
                refs[s, integ] = hdr_images.read_image(out)[2]

    head = (f"{'scene':<11} {'algorithm':<12} {'iter':>5} {'svcm s':>8} {'neumann s':>9} {'ratio':>6} "
            f"{'svcm it/s':>9} {'nm it/s':>8} {'svcm cpu s':>10} {'nm cpu s':>8} {'cpu ratio':>9} "
            f"{'svcm own s':>10} {'nm render s':>11}")
    if a.reference:
        head += f" {'svcm relMSE':>11} {'nm relMSE':>10} {'eff':>6} {'eff trim':>8}"
    rows = []
    for s in scenes:
        scene = os.path.join(SCENE_DIR, f"smallvcm-{s}.json")
        for alg, integ in pairs:
            sv_out = os.path.join(work, f"smallvcm_{s}_{alg}.hdr")
            nm_out = os.path.join(work, f"neumann_{s}_{integ}.pfm")
            n = iterations[alg]
            sv, nm = [], []
            for _ in range(a.repeat):
                sv.append(run_smallvcm(svcm, SCENES[s], alg, n, a.threads, preexec, sv_out))
                nm.append(run_neumann(exe, scene, integ, n, a.threads, preexec, nm_out))
            sv_wall, _, sv_own, sv_cmd = min(sv, key=lambda r: r[0])
            nm_wall, _, nm_render, nm_cmd = min(nm, key=lambda r: r[0])
            sv_cpu, nm_cpu = min(r[1] for r in sv), min(r[1] for r in nm)
            print("  " + " ".join(sv_cmd))
            print("  " + " ".join(nm_cmd))
            row = (f"{s:<11} {alg + '/' + integ:<12} {n:>5} {sv_wall:>8.2f} {nm_wall:>9.2f} "
                   f"{sv_wall / nm_wall:>6.2f} {n / sv_wall:>9.2f} {n / nm_wall:>8.2f} "
                   f"{sv_cpu:>10.2f} {nm_cpu:>8.2f} {sv_cpu / nm_cpu:>9.2f} {fmt(sv_own, '>10.2f')} {nm_render:>11.2f}")
            if a.reference:
                ref = refs[s, integ]
                im_sv, im_nm = hdr_images.read_image(sv_out)[2], hdr_images.read_image(nm_out)[2]
                e_sv, e_nm = hdr_images.rel_mse(im_sv, ref), hdr_images.rel_mse(im_nm, ref)
                t_sv, t_nm = hdr_images.rel_mse(im_sv, ref, trim=0.001), hdr_images.rel_mse(im_nm, ref, trim=0.001)
                row += (f" {e_sv:>11.4g} {e_nm:>10.4g} {(e_sv * sv_cpu) / (e_nm * nm_cpu):>6.2f}"
                        f" {(t_sv * sv_cpu) / (t_nm * nm_cpu):>8.2f}")
            rows.append(row)
    print("load average at end: %.2f %.2f %.2f" % os.getloadavg())
    print()
    print(head)
    for r in rows:
        print(r)
    if not a.keep:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
