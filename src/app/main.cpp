// The neumann command line: `neumann render SCENE.json|SCENE.pbrt ...` and `neumann info SCENE`.
// The only place allowed to exit(): library code reports into Diagnostics and returns.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "app/compare_command.h"
#include "app/fatal_error.h"
#include "app/render_command.h"
#include "core/fp_traps.h"
#include "core/process_group.h"
#ifdef NEU_HAVE_MPI
#include "distributed/mpi_process_group.h"
#endif

namespace {

std::atomic<bool> g_cancel{false};
std::atomic<bool> g_rendering{false};
std::atomic<int64_t> g_first_sigint_ns{0};

int64_t monotonic_ns() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);  // async-signal-safe
    return int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

void say(const char* msg) {
    // write(2) is async-signal-safe, stdio is not.
    size_t n = 0;
    while (msg[n]) ++n;
    ssize_t w = ::write(STDERR_FILENO, msg, n);
    (void)w;
}

extern "C" void on_sigint(int) {
    // Before rendering starts nothing has been written, so Ctrl-C ends the process at once. During
    // a render the first Ctrl-C drops the unfinished pass and writes what the finished ones made; a
    // second one, pressed at least half a second later, quits at once. Copies of the first signal
    // that arrive together (timeout(1) signals both the command and its process group) do not
    // count as a second press.
    if (!g_rendering.load()) {
        say("\nneumann: interrupted before rendering; nothing written\n");
        std::_Exit(130);
    }
    const int64_t now = monotonic_ns();
    if (!g_cancel.exchange(true)) {
        g_first_sigint_ns.store(now);
        say("\nneumann: stopping... (Ctrl-C again to quit at once)\n");
        return;
    }
    if (now - g_first_sigint_ns.load() > 500000000) std::_Exit(130);
}

/// A finite number > 0, or `what` and the value given.
CLI::Validator positive_number(const std::string& what, const std::string& description) {
    return CLI::Validator(
        [what](const std::string& v) -> std::string {
            try {
                size_t end = 0;
                const double t = std::stod(v, &end);
                if (end == v.size() && t > 0 && std::isfinite(t)) return {};
            } catch (const std::exception&) {}
            return what + ", got '" + v + "'";
        },
        description);
}

/// The number of processes mpirun (OpenMPI, or a PMI launcher) started this one among; 0 when it
/// was not started by one. MPI is initialised only then, so the plain executable is unchanged.
int launched_ranks() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
        if (const char* s = std::getenv(v)) return std::max(1, std::atoi(s));
    return std::getenv("PMIX_RANK") ? 1 : 0;
}

int run_command(int argc, char** argv, const neumann::ProcessGroup* group) {
    using namespace neumann;
    // Installed first, so that Ctrl-C at any moment follows the rules of on_sigint.
    std::signal(SIGINT, on_sigint);
    CLI::App app{"neumann: a physically based renderer"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "neumann 0.1.0");

    RenderArgs args;
    auto* render = app.add_subcommand("render", "Render a scene to an image");
    render->add_option("scene", args.scene, "Scene file: JSON, pbrt-v4 (.pbrt), Mitsuba 3 (.xml) or glTF 2.0 (.gltf, .glb)")->required();
    render->add_option("-o,--output", args.output, "Output image: .exr/.pfm (linear float), .hdr (RGBE), .png (tone-mapped sRGB); default: SCENE.png, or a .pbrt file's Film filename");
    render->add_option("--integrator", args.integrator, "Integrator: path, light, bdpt, ao, normals, albedo");
    render->add_option("--spp", args.spp, "Samples per pixel")->check(CLI::Range(1, 1 << 24));
    render->add_option("--time", args.time_s, "Time budget in seconds of rendering (whole passes; loading not counted)")
        ->check(positive_number("--time must be a number of seconds > 0", "SECONDS > 0"));
    render->add_option("--clamp", args.clamp,
                       "Biased firefly clamp: scale every sample and splat whose largest RGB component exceeds L down to L")
        ->check(positive_number("--clamp must be a radiance > 0", "L > 0"));
    render->add_option("--threads", args.threads, "Worker threads (0 = all cores)")->check(CLI::Range(0, 4096));
    render->add_option("--seed", args.seed, "Random seed");
    render->add_option("--max-depth", args.max_depth, "Maximum number of scattering events")->check(CLI::Range(0, 1 << 16));
    render->add_option("--resolution", args.resolution, "Image size WxH, e.g. 640x480");
    render->add_option("--crop", args.crop,
                       "Render only the window x0,y0,x1,y1 of the image (pixels, x1 and y1 excluded); the output is its size");
    render->add_option("--aov", args.aov,
                       "Extra EXR layers, comma-separated: alpha, albedo, normal, depth, variance");
    render->add_option("--accel", args.accel, "Acceleration structure: bvh, bvh-sbvh, kdtree, embree, bruteforce");
    render->add_option("--sampler", args.sampler, "Sampler: independent, stratified, sobol");
    render->add_option("--stats", args.stats, "Write render statistics as JSON to this file");
    render->add_option("--param", args.params,
                       "Integrator parameter NAME=VALUE (repeatable; `neumann info --integrators` lists them)");
    render->add_option("-D", args.defines,
                       "Mitsuba scenes: NAME=VALUE replaces <default name=NAME> (repeatable), e.g. -D spp=64");
    render->add_option("--write-strategies", args.write_strategies,
                       "bdpt: write each (s, t) strategy's weighted and unweighted image as EXR into this folder "
                       "(--param write_strategies=DIR)");
    render->add_option("--write-techniques", args.write_techniques,
                       "vcm, bpm: write the connections' and merging's shares of the image as connections.exr and "
                       "merging.exr into this folder (--param write_techniques=DIR)");
    render->add_option("--checkpoint", args.checkpoint,
                       "Write the render's whole state to this file every --checkpoint-every seconds, at the end and on Ctrl-C");
    render->add_option("--checkpoint-every", args.checkpoint_every_s, "Seconds between checkpoints (default 60)")
        ->check(positive_number("--checkpoint-every must be a number of seconds > 0", "SECONDS > 0"));
    render->add_option("--resume", args.resume,
                       "Continue the render saved in this checkpoint (the same scene and settings; refused otherwise)");
    render->add_option("--reference", args.reference, "Reference image (linear: .exr, .pfm, .hdr) for --error-log");
    render->add_option("--error-log", args.error_log,
                       "CSV of relMSE and MAPE against --reference after every pass (pass, spp, seconds, relmse, mape)");
    render->add_option("--write-partial-images", args.partial_every_s,
                       "Write the output image every SECONDS during the render (between passes)")
        ->check(positive_number("--write-partial-images must be a number of seconds > 0", "SECONDS > 0"));
    render->add_option("--dump-rays", args.dump_rays,
                       "Write a sample of the traced rays as PREFIX.closest.nrays and PREFIX.shadow.nrays "
                       "(neumann-bench-accel --rays-file / --shadow-rays-file replays them)");
    render->add_option("--dump-rays-every", args.dump_rays_every, "With --dump-rays: keep about one ray in N (default 16)")
        ->check(CLI::Range(1, 1 << 30));
    render->add_option("--serve", args.serve,
                       "Live preview: serve a page at HOST:PORT (loopback only; port 0 picks a free one) with the "
                       "converging image, progress, an exposure slider and a stop button");
    render->add_flag("--serve-remote", args.serve_remote,
                     "Let --serve listen on an address other machines can reach (they can watch and stop the render)");
    render->add_flag("--quiet,-q", args.quiet, "No progress bar or summary");
    bool fp_traps = false;
    render->add_flag("--fp-traps", fp_traps,
                     "Debugging: stop with SIGFPE at the first invalid operation, division by zero or overflow "
                     "(also NEUMANN_FP_TRAPS=1)");

    InfoArgs info_args;
    auto* info = app.add_subcommand("info", "Describe a scene (shapes, triangles, lights, materials, bounds) or the integrators");
    info->add_option("scene", info_args.scene, "Scene file: JSON, pbrt-v4 (.pbrt), Mitsuba 3 (.xml) or glTF 2.0 (.gltf, .glb)");
    info->add_flag("--integrators", info_args.integrators, "List every integrator with its parameters, types, defaults and ranges");
    info->add_option("--accel", info_args.accel,
                     "Acceleration structure to build and time (with --accel-stats a comma-separated list, e.g. "
                     "bvh,bvh-sbvh,kdtree,bruteforce)");
    info->add_flag("--accel-stats", info_args.accel_stats,
                   "Build each --accel structure over the scene's triangles and print its node and leaf counts, depth and "
                   "leaf-size histograms, SAH cost, bytes per triangle and build time");

    CompareArgs compare_args;
    auto* compare = add_compare_command(app, compare_args);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    }

    if (fp_traps || fp_traps_requested_by_environment()) {
        if (!enable_fp_traps()) std::fprintf(stderr, "neumann: --fp-traps is not supported on this platform\n");
    }
    if (group && group->size() > 1 && !*render) {
        std::fprintf(stderr, "neumann: error: only `render` runs distributed under mpirun -np N (docs/distributed.md)\n");
        return 2;
    }
    if (*render) {
        args.group = group;
        args.cancel = &g_cancel;
        args.rendering = &g_rendering;
        return run_render(args);
    }
    if (*info) return run_info(info_args);
    if (*compare) {
        compare_args.cancel = &g_cancel;
        compare_args.rendering = &g_rendering;
        return run_compare(compare_args);
    }
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    const int ranks = launched_ranks();
#ifdef NEU_HAVE_MPI
    std::unique_ptr<neumann::MpiProcessGroup> group;
    if (ranks > 0) group = std::make_unique<neumann::MpiProcessGroup>(argc, argv);
    const neumann::ProcessGroup* process_group = group.get();
    // A process that fails while the others may wait for it in a collective ends them all (no
    // image is written); one that succeeded, or was interrupted after every rank had finished
    // (130), finalises MPI on the way out.
    auto finish = [&](int code) {
        if (code != 0 && code != 130 && group && group->size() > 1) {
            std::fflush(stderr);
            group->abort(code);
        }
        return code;
    };
#else
    if (ranks > 1) {
        std::fprintf(stderr, "neumann: error: started by mpirun with %d processes, but this neumann was built without MPI "
                             "(docs/distributed.md)\n", ranks);
        return 2;
    }
    const neumann::ProcessGroup* process_group = nullptr;
    auto finish = [](int code) { return code; };
#endif
    try {
        return finish(run_command(argc, argv, process_group));
    } catch (...) {
        const neumann::FatalError f = neumann::describe_exception(std::current_exception());
        std::fprintf(stderr, "%s\n", f.message.c_str());
        return finish(f.exit_code);
    }
}
