#include "app/render_command.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>

#include <fmt/format.h>

#include "app/checkpoint_file.h"
#include "app/fatal_error.h"
#include "app/live_preview.h"
#include "app/progress_bar.h"
#include "app/render_observers.h"
#include "core/parallel.h"
#include "core/process_group.h"
#include "core/read_file.h"
#include "film/io/image_io.h"
#include "film/tonemap.h"
#include "integrators/integrator.h"
#include "integrators/registry.h"
#include "scene/loaders/json.h"
#include "scene_file/scene_file.h"

namespace neumann {

namespace fs = std::filesystem;

namespace {


std::string lower_extension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

bool parse_resolution(const std::string& s, int& w, int& h) {
    int a = 0, b = 0;
    char x = 0, extra = 0;
    if (std::sscanf(s.c_str(), "%d%c%d%c", &a, &x, &b, &extra) != 3 || (x != 'x' && x != 'X')) return false;
    if (a < 1 || b < 1 || a > 16384 || b > 16384) return false;
    w = a;
    h = b;
    return true;
}

/// "x0,y0,x1,y1" in pixels; the range is checked once the resolution is known.
bool parse_crop(const std::string& s, CropWindow& c) {
    char extra = 0;
    return std::sscanf(s.c_str(), "%d,%d,%d,%d%c", &c.x0, &c.y0, &c.x1, &c.y1, &extra) == 4;
}

/// A comma-separated list of layer names; false with the first unknown name in `bad`.
bool parse_layers(const std::string& s, LayerRequest& r, std::string& bad) {
    size_t start = 0;
    for (;;) {
        const size_t end = s.find(',', start);
        const std::string name = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
        if (name == "albedo") r.albedo = true;
        else if (name == "normal") r.normal = true;
        else if (name == "depth") r.depth = true;
        else if (name == "variance") r.variance = true;
        else if (name == "alpha") r.alpha = true;
        else { bad = name; return false; }
        if (end == std::string::npos) return true;
        start = end + 1;
    }
}

/// Fails early (before a long render) when the output cannot be created.
bool check_writable(const std::string& path, std::string& error) {
    fs::path p(path);
    fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) { error = "output folder '" + dir.string() + "' does not exist"; return false; }
    if (fs::is_directory(p, ec)) { error = "output '" + path + "' is a folder"; return false; }
    std::string probe = path + ".probe." + std::to_string(::getpid());
    std::FILE* f = std::fopen(probe.c_str(), "wb");
    if (!f) { error = "cannot write to '" + path + "': " + std::strerror(errno); return false; }
    std::fclose(f);
    fs::remove(probe, ec);
    return true;
}

bool write_text_atomically(const std::string& path, const std::string& text, std::string& error) {
    std::string tmp = path + ".tmp." + std::to_string(::getpid());
    {
        std::ofstream out(tmp, std::ios::binary);
        if (!out) { error = "cannot write '" + path + "': " + std::strerror(errno); return false; }
        out << text;
        if (!out.good()) { error = "cannot write '" + path + "'"; fs::remove(tmp); return false; }
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) { error = "cannot rename '" + tmp + "' to '" + path + "': " + ec.message(); fs::remove(tmp, ec); return false; }
    return true;
}

/// The integrator's own counters as further members of the --stats object (",\n  \"name\": value" each).
std::string extra_stats_json(const std::vector<std::pair<std::string, double>>& stats) {
    std::string out;
    for (const auto& [name, value] : stats) out += fmt::format(",\n  \"{}\": {}", json::escape(name), value);
    return out;
}

/// The parameter values as NAME=VALUE, in the declaration's order.
std::string describe_params(const ParamSpec& spec, const ParamSet& p) {
    std::string out;
    for (const auto& [name, v] : param_values(spec, p)) out += (out.empty() ? "" : ",") + name + "=" + format_param_value(v);
    return out;
}

}  // namespace

int run_render(const RenderArgs& args) {
    // A distributed render (docs/distributed.md): every rank loads the scene and renders its
    // share; rank 0 alone reports progress and writes files, the others print only errors.
    const bool many = distributed(args.group), root = writes_results(args.group);
    const bool quiet = args.quiet || !root;
    if (many) {
        const char* unsupported = args.checkpoint ? "--checkpoint" : args.resume ? "--resume"
                                : args.partial_every_s ? "--write-partial-images" : args.reference ? "--reference"
                                : args.error_log ? "--error-log" : args.dump_rays ? "--dump-rays" : nullptr;
        if (unsupported) {
            print_error(std::string(unsupported) + " is not supported by a distributed render (mpirun -np N with N > 1)");
            return 2;
        }
    }
    // Diagnostics of the scene: warnings from rank 0, errors from every rank.
    auto print_diagnostics = [&](const Diagnostics& d) {
        if (root || d.has_errors()) d.print(stderr);
    };
    Diagnostics diag;
    SceneLoadOptions load;
    if (args.accel && !parse_accel_kind(*args.accel, load.accel)) {
        print_error("unknown --accel '" + *args.accel + "' (expected bvh, bvh-sbvh, kdtree, embree or bruteforce)");
        return 2;
    }
    int width = 0, height = 0;
    if (args.resolution && !parse_resolution(*args.resolution, width, height)) {
        print_error("--resolution must look like WIDTHxHEIGHT with both in [1, 16384], got '" + *args.resolution + "'");
        return 2;
    }
    CropWindow crop;
    if (args.crop && !parse_crop(*args.crop, crop)) {
        print_error("--crop must look like x0,y0,x1,y1 (pixels, x1 and y1 excluded), got '" + *args.crop + "'");
        return 2;
    }
    for (const std::string& d : args.defines) {
        // NAME=VALUE with a name $NAME can spell (letters, digits, '_'); the value may be empty.
        const size_t eq = d.find('=');
        const std::string name = eq == std::string::npos ? d : d.substr(0, eq);
        const bool name_ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
            return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
        });
        if (eq == std::string::npos || !name_ok) {
            print_error("-D must look like NAME=VALUE (NAME of letters, digits and '_'), got '" + d + "'");
            return 2;
        }
        load.defines.emplace_back(name, d.substr(eq + 1));
    }
    if (!load.defines.empty() && lower_extension(args.scene) != ".xml") {
        print_error("-D sets a Mitsuba scene's <default> values; '" + args.scene + "' is not a Mitsuba .xml file");
        return 2;
    }
    SamplerKind sampler_kind{};
    if (args.sampler && !parse_sampler_kind(*args.sampler, sampler_kind)) {
        print_error("unknown --sampler '" + *args.sampler + "' (expected independent, stratified or sobol)");
        return 2;
    }
    // A pbrt-v4 file names its image; it is known once the scene is read, so its checks wait.
    const bool output_from_scene = args.output.empty() && lower_extension(args.scene) == ".pbrt";
    std::string output = args.output.empty() ? fs::path(args.scene).stem().string() + ".png" : args.output;
    std::string ext = lower_extension(output);
    if (!output_from_scene && ext != ".exr" && ext != ".pfm" && ext != ".hdr" && ext != ".png") {
        print_error("unsupported output format '" + ext + "' for '" + output + "' (expected .exr, .pfm, .hdr or .png)");
        return 2;
    }
    LayerRequest layers;
    if (args.aov) {
        std::string bad;
        if (!parse_layers(*args.aov, layers, bad)) {
            print_error("unknown --aov '" + bad + "' (valid: alpha, albedo, normal, depth, variance)");
            return 2;
        }
        if (ext != ".exr" && !output_from_scene) { print_error("--aov needs an .exr output, got '" + output + "'"); return 2; }
    }
    // Alpha only when asked (Mitsuba always writes it): its first-hit ray per sample made the
    // path-traced Cornell box about 16 % slower.
    std::string io_error;
    if (root && !output_from_scene && !check_writable(output, io_error)) { print_error(io_error); return 2; }
    if (root && args.stats && !check_writable(*args.stats, io_error)) { print_error(io_error); return 2; }
    set_thread_count(args.threads.value_or(0));

    using clock = std::chrono::steady_clock;
    const auto load_start = clock::now();
    if (!quiet) std::fprintf(stderr, "neumann: loading %s\n", args.scene.c_str());
    LoadedScene loaded = load_scene(args.scene, diag, load);
    print_diagnostics(diag);
    if (!loaded) return 2;
    Scene* scene = loaded.scene.get();
    const double load_s = std::chrono::duration<double>(clock::now() - load_start).count();
    if (!quiet)
        std::fprintf(stderr, "neumann: loaded in %s: %zu triangles, %zu spheres, %zu lights; %s built in %s\n",
                     format_duration(load_s).c_str(), scene->triangle_count(), scene->spheres.size(), scene->lights.size(),
                     scene->accel() ? scene->accel()->name() : "no accelerator", format_duration(scene->accel_build_ms * 1e-3).c_str());
    const size_t skipped = scene->accel() ? scene->accel()->stats().skipped_triangles : 0;
    if (skipped > 0 && root)
        std::fprintf(stderr, "%s: warning: %zu of %zu triangles are degenerate (zero area or out-of-range indices) and were skipped\n",
                     args.scene.c_str(), skipped, scene->triangle_count());

    RenderSettings& s = loaded.settings;
    if (output_from_scene && !s.output.empty()) {
        output = s.output;
        ext = lower_extension(output);
        if (args.aov && ext != ".exr") { print_error("--aov needs an .exr output, got '" + output + "' (the Film's filename; give -o)"); return 2; }
        if (root && !check_writable(output, io_error)) { print_error(io_error); return 2; }
    }
    const std::string chosen = args.integrator.value_or(s.integrator);
    if (args.sampler) s.sampler = sampler_kind;
    if (args.resolution) {
        CameraDesc d = scene->camera.desc();
        d.width = width;
        d.height = height;
        scene->camera = Camera(d);
    }
    const int full_w = scene->camera.width(), full_h = scene->camera.height();
    // A crop window of the scene (pbrt's Film cropwindow, in fractions: pixels from ceil(f * size)).
    const RenderSettings::CropFraction& cf = s.crop;
    if (!args.crop && (cf.x0 > 0 || cf.x1 < 1 || cf.y0 > 0 || cf.y1 < 1)) {
        crop = {int(std::ceil(cf.x0 * float(full_w))), int(std::ceil(cf.y0 * float(full_h))),
                int(std::ceil(cf.x1 * float(full_w))), int(std::ceil(cf.y1 * float(full_h)))};
        if (crop.empty()) {
            print_error(fmt::format("the scene's crop window is empty at {}x{}", full_w, full_h));
            return 2;
        }
    }
    const bool cropped = args.crop || !crop.empty();
    if (args.crop && !(crop.x0 >= 0 && crop.y0 >= 0 && crop.x1 > crop.x0 && crop.y1 > crop.y0 && crop.x1 <= full_w &&
                       crop.y1 <= full_h)) {
        print_error(fmt::format("--crop {} is not a window of the {}x{} image (need 0 <= x0 < x1 <= {} and 0 <= y0 < y1 <= {})",
                                *args.crop, full_w, full_h, full_w, full_h));
        return 2;
    }
    const IntegratorEntry* entry = find_integrator(chosen);
    if (!entry) {
        std::string names;
        for (const auto& n : integrator_names()) names += (names.empty() ? "" : ", ") + n;
        print_error("unknown integrator '" + chosen + "' (available: " + names + ")");
        return 2;
    }
    Diagnostics param_diag;
    if (const std::string why = camera_support_error(chosen, scene->camera); !why.empty()) {
        print_error(args.scene + ": " + why);
        return 2;
    }
    std::string param_error;
    std::optional<ParamSet> params = integrator_params(s, chosen, *entry, args.params, param_diag, param_error);
    print_diagnostics(param_diag);
    if (!param_error.empty()) print_error("--param " + param_error);
    if (!params) return 2;
    s.integrator = chosen;

    RenderOptions opt = render_options(s);
    opt.seed = args.seed.value_or(s.seed);
    opt.max_depth = args.max_depth.value_or(s.max_depth);
    opt.time_budget_s = args.time_s.value_or(0);
    opt.spp = args.spp.value_or(args.time_s ? 0 : s.spp);
    opt.cancel = args.cancel;
    opt.clamp = float(args.clamp.value_or(s.clamp));
    opt.crop = crop;
    opt.layers = layers;
    opt.group = args.group;
    if (many && !root && std::getenv("NEU_TEST_MPI_SEED_OFFSET")) {
        // A test hook only (tests/app/mpi_render_test.cpp): ranks that disagree about the seed,
        // a distributed image that must differ from the one-process image.
        opt.seed += uint64_t(std::atoi(std::getenv("NEU_TEST_MPI_SEED_OFFSET")));
    }
    if (args.clamp && !(opt.clamp > 0 && std::isfinite(opt.clamp))) {
        print_error("--clamp must be a radiance > 0 within the float range, got " + std::to_string(*args.clamp));
        return 2;
    }
    if (args.write_strategies) {
        if (chosen != "bdpt") { print_error("--write-strategies needs --integrator bdpt"); return 2; }
        std::error_code ec;
        if (root) fs::create_directories(*args.write_strategies, ec);
        if (root && !fs::is_directory(*args.write_strategies, ec)) {
            print_error("cannot create the strategies folder '" + *args.write_strategies + "'");
            return 2;
        }
        params->set("write_strategies", *args.write_strategies);
    }
    if (args.write_techniques) {
        if (chosen != "vcm" && chosen != "bpm") { print_error("--write-techniques needs --integrator vcm or bpm"); return 2; }
        std::error_code ec;
        if (root) fs::create_directories(*args.write_techniques, ec);
        if (root && !fs::is_directory(*args.write_techniques, ec)) {
            print_error("cannot create the techniques folder '" + *args.write_techniques + "'");
            return 2;
        }
        params->set("write_techniques", *args.write_techniques);
    }
    if (args.checkpoint_every_s && !args.checkpoint) { print_error("--checkpoint-every needs --checkpoint FILE"); return 2; }
    // What a checkpoint belongs to: everything that changes the image, and the scene file's bytes.
    CheckpointIdentity identity;
    std::string resume_state;
    int checkpoints_written = 0;
    double checkpoint_s = 0;  // spent writing them, inside the render's time
    Checkpointing checkpointing;
    if (args.checkpoint || args.resume) {
        const std::optional<std::string> scene_bytes = read_whole_file(args.scene, io_error);
        identity = {{"build", "neumann 0.1.0 " + std::to_string(sizeof(void*) * 8) + "-bit"},
                    {"scene", content_hash(scene_bytes.value_or(""))},
                    {"integrator", chosen},
                    {"parameters", describe_params(entry->params(), *params)},
                    {"seed", std::to_string(opt.seed)},
                    {"max_depth", std::to_string(opt.max_depth)},
                    {"resolution", fmt::format("{}x{}", full_w, full_h)},
                    {"crop", fmt::format("{},{},{},{}", crop.x0, crop.y0, crop.x1, crop.y1)},
                    {"sampler", std::to_string(int(opt.sampler))},
                    {"filter", std::to_string(int(opt.filter))},
                    {"clamp", fmt::format("{}", opt.clamp)},
                    {"accel", scene->accel() ? scene->accel()->name() : "none"},
                    {"aov", args.aov.value_or("")}};
    }
    if (args.resume) {
        int spp_there = 0;
        if (!read_checkpoint(*args.resume, identity, resume_state, spp_there, io_error)) { print_error(io_error); return 2; }
        opt.resume = &resume_state;
        if (!args.quiet) std::fprintf(stderr, "neumann: resuming %s at %d spp\n", args.resume->c_str(), spp_there);
    }
    if (args.checkpoint) {
        checkpointing.every_s = args.checkpoint_every_s.value_or(60);
        checkpointing.write = [&](std::string&& state, int spp_done) {
            const auto t0 = clock::now();
            std::string error;
            if (!write_checkpoint(*args.checkpoint, identity, state, spp_done, error)) print_error(error);
            ++checkpoints_written;
            checkpoint_s += std::chrono::duration<double>(clock::now() - t0).count();
        };
        opt.checkpoint = &checkpointing;
    }
    ImageWriteOptions write_options;
    if (cropped) {
        // EXR keeps where the crop sits: its data window inside the full display window.
        write_options.display_width = full_w;
        write_options.display_height = full_h;
        write_options.data_x = crop.x0;
        write_options.data_y = crop.y0;
    }
    auto integrator = entry->make(*params);
    // A false-colour image (the cost view's heat map) goes to a PNG as it is, partial images too.
    const bool as_is = integrator->false_color_image();
    RenderObservers observers;
    const CropWindow rendered = render_window(crop, full_w, full_h);
    if (!observers.setup(args, {output, ext, as_is ? 0.0f : s.exposure, as_is ? ToneCurve::None : s.tonemap, write_options},
                         rendered.width(), rendered.height(), io_error)) {
        print_error(io_error);
        return 2;
    }
    // The live preview runs on rank 0, which decides every pass (its stop button included).
    LivePreview preview;
    if (root && !preview.setup(args, {args.scene, integrator->name(), output, rendered.width(), rendered.height(),
                              as_is ? 0.0f : s.exposure, as_is ? ToneCurve::None : s.tonemap, as_is},
                       io_error)) {
        print_error(io_error);
        return 2;
    }
    // The URL even with --quiet: without it the preview cannot be used.
    if (preview.active()) std::fprintf(stderr, "neumann: live preview at %s\n", preview.url().c_str());
    opt.stop = preview.stop_flag();
    const auto observed = observers.hook();
    if (observed || preview.active())
        opt.pass_finished = [&, observed](const RenderProgress& p, const std::function<Image()>& develop) {
            // Developed at most once per pass, whoever asks first.
            std::optional<Image> image;
            const std::function<Image()> once = [&] {
                if (!image) image = develop();
                return *image;
            };
            if (observed) observed(p, once);
            preview.pass_finished(p, once);
        };
    ProgressBar bar(quiet ? ProgressBar::Mode::Off
                               : (::isatty(STDERR_FILENO) ? ProgressBar::Mode::Terminal : ProgressBar::Mode::Lines));
    opt.progress = [&](const RenderProgress& p) {
        bar.update(p);
        preview.progress(p, opt.spp);
    };

    // At most 2^21 rays of each kind (64 MiB per file), those of smallest hash.
    std::optional<RayLog> ray_log;
    if (args.dump_rays) {
        ray_log.emplace(uint32_t(args.dump_rays_every), size_t(1) << 21);
        scene->ray_log = &*ray_log;
    }
    if (args.rendering) args.rendering->store(true);
    RenderResult result = integrator->render(*scene, opt);
    scene->ray_log = nullptr;
    bar.finish();
    // The other ranks' share is on rank 0 now: what they made is not a result of its own.
    if (!root) return 0;
    if (ray_log && result.spp > 0 &&
        !ray_log->write(*args.dump_rays + ".closest.nrays", *args.dump_rays + ".shadow.nrays", io_error)) {
        print_error(io_error);
        return 1;
    }
    if (result.spp > 0 && !observers.finish(result, result.warnings, io_error)) { print_error(io_error); return 1; }
    for (const std::string& w : result.warnings) std::fprintf(stderr, "neumann: warning: %s\n", w.c_str());
    if (!result.error.empty()) {
        print_error((args.resume ? "--resume " + *args.resume + ": " : std::string()) + result.error);
        return 2;
    }
    if (args.warnings) *args.warnings = result.warnings;
    if (result.cancelled && result.spp == 0) {
        // Nothing finished: an image of zeros would only replace whatever the user has.
        std::fprintf(stderr, "neumann: interrupted before the first pass finished; nothing written\n");
        return 130;
    }
    if (result.cancelled && !quiet) std::fprintf(stderr, "neumann: interrupted; writing the %d spp rendered so far\n", result.spp);
    const bool stopped = preview.stop_requested() && !result.cancelled;
    if (stopped && !quiet) std::fprintf(stderr, "neumann: stopped from the live preview at %d spp\n", result.spp);

    // Linear formats keep scene radiance untouched; PNG gets exposure, the tone curve and sRGB.
    const Image out_image = ext == ".png" && !as_is ? tonemap(result.image, s.exposure, s.tonemap) : result.image;
    if (!result.layers.empty()) write_options.channels = &result.layers;
    if (!write_image(output, out_image, io_error, write_options)) { print_error(io_error); return 1; }
    preview.finished(result.image, result.cancelled ? "interrupted" : stopped ? "stopped" : "finished");

    const CropWindow window = render_window(crop, full_w, full_h);
    double sps = result.seconds > 0 ? double(result.samples) / result.seconds : 0;
    if (args.stats) {
        const double rps = result.seconds > 0 ? double(result.rays) / result.seconds : 0.0;
        const std::string text = fmt::format(
            "{{\n  \"integrator\": \"{}\",\n  \"spp\": {},\n  \"seconds\": {:.6f},\n  \"threads\": {},\n  \"ranks\": {},\n"
            "  \"rays\": {},\n  \"samples\": {},\n  \"samples_per_second\": {:.3f},\n  \"rays_per_second\": {:.3f},\n"
            "  \"invalid_samples\": {},\n  \"resolution\": [{}, {}],\n  \"accel\": \"{}\",\n  \"accel_build_ms\": {:.3f},\n"
            "  \"crop\": [{}, {}, {}, {}],\n  \"triangles\": {},\n  \"skipped_triangles\": {},\n  \"cancelled\": {},\n  \"scene\": \"{}\",\n"
            "  \"output\": \"{}\"{}\n}}\n",
            integrator->name(), result.spp, result.seconds, thread_count(), args.group ? args.group->size() : 1, result.rays, result.samples, sps, rps,
            result.invalid_samples, scene->camera.width(), scene->camera.height(), scene->accel() ? scene->accel()->name() : "none",
            scene->accel_build_ms, window.x0, window.y0, window.x1, window.y1, scene->triangle_count(), skipped, result.cancelled ? "true" : "false", json::escape(args.scene),
            json::escape(output),
            extra_stats_json(result.extra_stats) +
                (args.checkpoint ? fmt::format(",\n  \"checkpoints\": {},\n  \"checkpoint_seconds\": {:.6f}", checkpoints_written, checkpoint_s)
                                 : std::string()) +
                (preview.active() ? fmt::format(",\n  \"stopped_from_preview\": {}", stopped ? "true" : "false") : std::string()));
        if (!write_text_atomically(*args.stats, text, io_error)) { print_error(io_error); return 1; }
    }
    if (!quiet) {
        std::fprintf(stderr, "neumann: wrote %s (%dx%d, %s, %d spp, %s rendering after %s loading, %.2f Msamples/s, %.2f Mrays/s)\n",
                     fs::absolute(output).string().c_str(), result.image.width, result.image.height,
                     integrator->name(), result.spp, format_duration(result.seconds).c_str(), format_duration(load_s).c_str(),
                     sps * 1e-6, result.seconds > 0 ? double(result.rays) / result.seconds * 1e-6 : 0.0);
        if (result.invalid_samples > 0)
            std::fprintf(stderr, "neumann: warning: %llu invalid (NaN/inf/negative) samples were discarded\n",
                         static_cast<unsigned long long>(result.invalid_samples));
    }
    return result.cancelled ? 130 : 0;  // 130: interrupted, as shells report SIGINT
}

namespace {

/// "value:count" for every non-empty bin, in order; beyond 16 values, bins of powers of two
/// ("0", "1", "2-3", "4-7", ...) so that a histogram of leaf sizes stays one line.
std::string histogram_text(const std::vector<uint64_t>& h) {
    std::string out;
    auto add = [&](const std::string& label, uint64_t n) {
        if (n) out += fmt::format("{}{}:{}", out.empty() ? "" : " ", label, n);
    };
    if (h.size() <= 17) {
        for (size_t i = 0; i < h.size(); ++i) add(std::to_string(i), h[i]);
    } else {
        add("0", h[0]);
        for (size_t lo = 1; lo < h.size(); lo *= 2) {
            const size_t hi = std::min(2 * lo, h.size()) - 1;
            uint64_t n = 0;
            for (size_t i = lo; i <= hi; ++i) n += h[i];
            add(lo == 2 * lo - 1 ? std::to_string(lo) : fmt::format("{}-{}", lo, 2 * lo - 1), n);
        }
    }
    return out.empty() ? "(none)" : out;
}

/// `info --accel-stats`: one structure built over the scene's triangles (spheres are not in it).
void print_accel_stats(const Scene& sc, AccelKind kind) {
    const TriangleInput input{sc.positions, sc.indices};
    const std::unique_ptr<Accel> a = build_accel(kind, input);
    std::printf("\naccel-stats  %s\n", accel_kind_name(kind));
    if (!a) {
        std::printf("  not available in this build\n");
        return;
    }
    const AccelStats st = a->stats();
    const AccelStructureStats ss = a->structure_stats();
    const size_t tris = sc.triangle_count();
    const bool opaque = kind == AccelKind::Embree;
    std::printf("  build time       %.2f ms\n", st.build_ms);
    std::printf("  memory           %zu bytes, %.1f bytes/triangle\n", st.bytes, tris ? double(st.bytes) / double(tris) : 0.0);
    if (opaque) {
        std::printf("  nodes            n/a (Embree keeps its tree to itself; no traversal counts either)\n");
        return;
    }
    std::printf("  nodes            %llu inner, %llu leaves (%llu empty), %zu in the traversal layout\n",
                static_cast<unsigned long long>(ss.inner_nodes), static_cast<unsigned long long>(ss.leaves),
                static_cast<unsigned long long>(ss.empty_leaves), st.node_count);
    std::printf("  references       %llu (%.3f per triangle), %zu triangles skipped\n",
                static_cast<unsigned long long>(ss.references), tris ? double(ss.references) / double(tris) : 0.0,
                st.skipped_triangles);
    std::printf("  max depth        %d (%s)\n", st.max_depth, ss.depth_unit.c_str());
    std::printf("  SAH cost         %.3f (traversal 1 per inner node, 1 per triangle, areas relative to the root box;\n"
                "                   BVH: of the binary build tree before the 8-wide collapse)\n", st.sah_cost);
    std::printf("  build cost model %s\n", ss.build_cost_model.c_str());
    std::printf("  leaves at depth  %s\n", histogram_text(ss.leaves_at_depth).c_str());
    std::printf("  leaf sizes       %s\n", histogram_text(ss.leaves_of_size).c_str());
}

}  // namespace

int run_info(const InfoArgs& args) {
    if (args.integrators) std::fputs(describe_integrators().c_str(), stdout);
    if (args.scene.empty()) {
        if (args.integrators) return 0;
        print_error("info needs a scene file or --integrators");
        return 2;
    }
    Diagnostics diag;
    SceneLoadOptions load;
    std::vector<AccelKind> stats_kinds;
    if (args.accel_stats) {
        size_t start = 0;
        for (;;) {
            const size_t comma = args.accel.find(',', start);
            const std::string name = args.accel.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
            AccelKind k;
            if (!parse_accel_kind(name, k)) {
                print_error("unknown --accel '" + name + "' (bvh, bvh-sbvh, kdtree, embree, bruteforce)");
                return 2;
            }
            stats_kinds.push_back(k);
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
        load.accel = stats_kinds.front();
    } else if (!parse_accel_kind(args.accel, load.accel)) {
        print_error("unknown --accel '" + args.accel + "'");
        return 2;
    }
    LoadedScene loaded = load_scene(args.scene, diag, load);
    const RenderSettings& settings = loaded.settings;
    if (loaded) {
        if (const IntegratorEntry* own = find_integrator(settings.integrator)) {
            ParamSet unused(own->params());
            apply_scene_params(own->params(), own->name, settings.integrator_params, unused, diag);
        }
    }
    diag.print(stderr);
    if (!loaded || diag.has_errors()) return 2;
    const Scene& sc = *loaded.scene;
    // An emitting mesh, quad or disk is one light to the user however many triangles it has.
    size_t area_triangles = 0, area_spheres = 0, point = 0, spot = 0, dir = 0, env = 0;
    for (const Light& l : sc.lights) {
        std::visit([&](const auto& x) {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, TriangleLight>) ++area_triangles;
            else if constexpr (std::is_same_v<T, SphereLight>) ++area_spheres;
            else if constexpr (std::is_same_v<T, PointLight>) ++point;
            else if constexpr (std::is_same_v<T, SpotLight>) ++spot;
            else if constexpr (std::is_same_v<T, DirectionalLight>) ++dir;
            else ++env;
        }, l);
    }
    Bounds3f b = sc.bounds();
    AccelStats st = sc.accel()->stats();
    std::printf("scene        %s\n", args.scene.c_str());
    if (sc.camera.is_orthographic())
        std::printf("camera       %dx%d, orthographic, extent %.4g\n", sc.camera.width(), sc.camera.height(),
                    double(sc.camera.desc().ortho_extent));
    else
        std::printf("camera       %dx%d, fov %.2f deg%s\n", sc.camera.width(), sc.camera.height(), double(sc.camera.desc().fov_deg),
                    sc.camera.is_pinhole() ? "" : ", thin lens");
    std::printf("shapes       %zu\n", sc.shape_count);
    std::printf("triangles    %zu\n", sc.triangle_count());
    if (const Accel* ia = sc.instance_accel()) {
        // Instanced meshes: stored once per prototype, placed once per instance.
        size_t stored = 0, placed = 0;
        for (const MeshPrototype& p : sc.prototypes) stored += p.triangle_count();
        for (const MeshInstance& in : sc.instances) placed += sc.prototypes[in.prototype].triangle_count();
        std::printf("instances    %zu of %zu prototypes: %zu triangles stored, %zu placed; two-level structure %.1f MB, built in %.2f ms\n",
                    sc.instances.size(), sc.prototypes.size(), stored, placed, double(ia->stats().bytes) / 1e6, ia->stats().build_ms);
    }
    std::printf("spheres      %zu\n", sc.spheres.size());
    std::printf("materials    %zu\n", sc.materials.size() - 1);
    std::printf("textures     %zu\n", sc.textures.size());
    const size_t area = sc.emitting_shape_count;
    auto plural = [](size_t n, const char* word) { return fmt::format("{} {}{}", n, word, n == 1 ? "" : "s"); };
    std::string area_parts;
    if (area_triangles) area_parts = plural(area_triangles, "triangle");
    if (area_spheres) area_parts += (area_parts.empty() ? "" : " and ") + plural(area_spheres, "sphere");
    const std::string area_text = plural(area, "shape") + (area_parts.empty() ? "" : " of " + area_parts);
    std::printf("lights       %zu (area %s, point %zu, spot %zu, directional %zu, environment %zu)\n",
                area + point + spot + dir + env, area_text.c_str(), point, spot, dir, env);
    std::printf("bounds       (%g, %g, %g) - (%g, %g, %g)\n", double(b.lo.x), double(b.lo.y), double(b.lo.z), double(b.hi.x),
                double(b.hi.y), double(b.hi.z));
    // Embree keeps its tree to itself: its node count and SAH cost are unknown, not zero.
    const bool opaque_tree = std::string_view(sc.accel()->name()) == "embree";
    const std::string nodes = opaque_tree ? "nodes n/a" : fmt::format("{} nodes", st.node_count);
    const std::string sah = opaque_tree ? "n/a" : fmt::format("{:.2f}", st.sah_cost);
    std::printf("accel        %s: built in %.2f ms, %s, %.1f bytes/triangle, SAH cost %s, %zu triangles skipped\n",
                sc.accel()->name(), sc.accel_build_ms, nodes.c_str(),
                sc.triangle_count() ? double(st.bytes) / double(sc.triangle_count()) : 0.0, sah.c_str(), st.skipped_triangles);
    std::printf("settings     integrator %s, %d spp, max depth %d, sampler %s, seed %llu\n", settings.integrator.c_str(),
                settings.spp, settings.max_depth, sampler_kind_name(settings.sampler),
                static_cast<unsigned long long>(settings.seed));
    for (AccelKind kind : stats_kinds) print_accel_stats(sc, kind);
    return 0;
}

}  // namespace neumann
