#include "app/compare_command.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <set>

#include <fmt/format.h>

#include "app/atomic_file.h"
#include "app/fatal_error.h"
#include "app/error_log.h"
#include "app/html_report.h"
#include "app/render_command.h"
#include "core/read_file.h"
#include "film/image_metrics.h"
#include "film/io/image_io.h"
#include "integrators/registry.h"
#include "scene_file/scene_file.h"

namespace neumann {

namespace fs = std::filesystem;

namespace {


std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    size_t start = 0;
    for (;;) {
        const size_t end = s.find(sep, start);
        std::string part = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
        while (!part.empty() && part.front() == ' ') part.erase(part.begin());
        while (!part.empty() && part.back() == ' ') part.pop_back();
        if (!part.empty()) out.push_back(part);
        if (end == std::string::npos) return out;
        start = end + 1;
    }
}

std::string available_integrators() {
    std::string names;
    for (const auto& n : integrator_names()) names += (names.empty() ? "" : ", ") + n;
    return names;
}

std::optional<Image> read_linear(const std::string& path, const std::string& what, std::string& error) {
    Diagnostics diag;
    std::optional<Image> img = read_image(path, diag);
    if (!img) {
        error = "cannot read " + what + " '" + path + "': " + diag.to_string();
        while (!error.empty() && error.back() == '\n') error.pop_back();
    }
    return img;
}

/// The "spp" member of a --stats file (0 if absent).
int stats_spp(const std::string& path) {
    std::string error;
    const std::optional<std::string> text = read_whole_file(path, error);
    std::smatch m;
    if (text && std::regex_search(*text, m, std::regex("\"spp\": ([0-9]+)"))) return std::stoi(m[1]);
    return 0;
}

/// The render command's arguments shared by every render of a comparison.
RenderArgs base_render_args(const CompareArgs& a) {
    RenderArgs r;
    r.scene = a.scene;
    r.resolution = a.resolution;
    r.threads = a.threads;
    r.seed = a.seed;
    r.quiet = a.quiet;
    r.cancel = a.cancel;
    r.rendering = a.rendering;
    return r;
}

/// A folder of our own for the renders' images and logs, removed when the comparison ends.
struct ScratchDir {
    fs::path path;
    ScratchDir() {
        path = fs::temp_directory_path() / ("neumann-compare-" + std::to_string(::getpid()));
        fs::create_directories(path);
    }
    ~ScratchDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

}  // namespace

CLI::App* add_compare_command(CLI::App& app, CompareArgs& args) {
    auto* c = app.add_subcommand("compare", "Render a scene with several integrators for the same time and write an HTML report");
    c->add_option("scene", args.scene, "Scene file: JSON, or pbrt-v4 (.pbrt)")->required();
    c->add_option("--integrators", args.integrators, "Integrators to compare, comma-separated (e.g. path,bdpt,sppm)");
    auto positive = [](const std::string& what) {
        return CLI::Validator(
            [what](const std::string& v) -> std::string {
                try {
                    size_t end = 0;
                    const double t = std::stod(v, &end);
                    if (end == v.size() && t > 0 && std::isfinite(t)) return {};
                } catch (const std::exception&) {}
                return what + ", got '" + v + "'";
            },
            "NUMBER > 0");
    };
    c->add_option("--time", args.time_s, "Seconds of rendering for each integrator")
        ->check(positive("--time must be a number of seconds > 0"));
    c->add_option("--reference", args.reference, "Reference image (.exr, .pfm, .hdr); default: render one");
    c->add_option("--ref-integrator", args.ref_integrator, "Integrator that renders the reference (default bdpt)");
    c->add_option("--ref-factor", args.ref_factor, "The reference renders for this many times --time (default 4)")
        ->check(positive("--ref-factor must be a number > 0"));
    c->add_option("--images", args.images, "Compare given images instead of (or besides) rendering: name=file.exr,...");
    c->add_option("-o,--output", args.output, "The HTML report (default: SCENE-compare.html)");
    c->add_option("--resolution", args.resolution, "Image size WxH, e.g. 320x240");
    c->add_option("--threads", args.threads, "Worker threads (0 = all cores)")->check(CLI::Range(0, 4096));
    c->add_option("--seed", args.seed, "Random seed of the compared renders");
    c->add_flag("--quiet,-q", args.quiet, "No progress output");
    return c;
}

int run_compare(const CompareArgs& args) {
    // Everything that can be checked is checked before the first render.
    const std::vector<std::string> integrators = split(args.integrators, ',');
    std::set<std::string> names{"reference"};
    for (const std::string& n : integrators) {
        if (!find_integrator(n)) {
            print_error("unknown integrator '" + n + "' in --integrators (available: " + available_integrators() + ")");
            return 2;
        }
        if (!names.insert(n).second) { print_error("'" + n + "' is named twice"); return 2; }
    }
    std::vector<std::pair<std::string, std::string>> given;
    if (args.images)
        for (const std::string& item : split(*args.images, ',')) {
            const size_t eq = item.find('=');
            if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
                print_error("--images takes name=file pairs, comma-separated, got '" + item + "'");
                return 2;
            }
            const std::string name = item.substr(0, eq);
            if (!names.insert(name).second) { print_error("'" + name + "' is named twice (or is 'reference')"); return 2; }
            given.push_back({name, item.substr(eq + 1)});
        }
    if (integrators.empty() && given.empty()) {
        print_error("nothing to compare: give --integrators (and --time) or --images");
        return 2;
    }
    if (!args.time_s && (!integrators.empty() || !args.reference)) {
        print_error(integrators.empty() ? "--time is needed to render the reference (or give --reference)"
                                        : "--time is needed: the seconds of rendering for each integrator");
        return 2;
    }
    if (!args.reference && !find_integrator(args.ref_integrator)) {
        print_error("unknown --ref-integrator '" + args.ref_integrator + "' (available: " + available_integrators() + ")");
        return 2;
    }
    const std::string output = args.output.empty() ? fs::path(args.scene).stem().string() + "-compare.html" : args.output;
    {
        const fs::path dir = fs::path(output).parent_path().empty() ? fs::path(".") : fs::path(output).parent_path();
        std::error_code ec;
        if (!fs::is_directory(dir, ec)) { print_error("the report's folder '" + dir.string() + "' does not exist"); return 2; }
    }
    std::string error;
    Report report;
    report.scene = args.scene;
    report.time_s = integrators.empty() ? 0 : args.time_s.value_or(0);
    if (args.reference) {
        std::optional<Image> ref = read_linear(*args.reference, "the reference", error);
        if (!ref) { print_error(error); return 2; }
        report.reference = std::move(*ref);
        report.reference_source = "the file " + *args.reference;
    }
    std::vector<ReportEntry> given_entries;
    for (const auto& [name, file] : given) {
        std::optional<Image> img = read_linear(file, "the image '" + name + "'", error);
        if (!img) { print_error(error); return 2; }
        ReportEntry e;
        e.name = name;
        e.source = "the file " + file;
        e.image = std::move(*img);
        given_entries.push_back(std::move(e));
    }

    // The scene's tone mapping is the report's; loading it also finds a broken scene at once.
    Diagnostics diag;
    LoadedScene loaded = load_scene(args.scene, diag);
    diag.print(stderr);
    if (!loaded) return 2;
    report.exposure = loaded.settings.exposure;
    report.tonemap = loaded.settings.tonemap;
    const uint64_t seed = args.seed.value_or(loaded.settings.seed);
    loaded = {};

    const ScratchDir scratch;
    if (!args.reference) {
        // Beside the report, so that the next comparison can take it with --reference. Another
        // seed than the compared renders, so that its noise is independent of theirs.
        const std::string ref_path = (fs::path(output).parent_path() / (fs::path(output).stem().string() + "-reference.exr")).string();
        RenderArgs r = base_render_args(args);
        r.integrator = args.ref_integrator;
        r.time_s = *args.time_s * args.ref_factor;
        r.seed = seed + 0x9e3779b97f4a7c15ull;
        r.output = ref_path;
        r.stats = (scratch.path / "reference.json").string();
        if (!args.quiet)
            std::fprintf(stderr, "neumann: compare: rendering the reference with %s for %g s\n", args.ref_integrator.c_str(), *r.time_s);
        if (const int rc = run_render(r); rc != 0) return rc;
        std::optional<Image> ref = read_linear(ref_path, "the reference", error);
        if (!ref) { print_error(error); return 1; }
        report.reference = std::move(*ref);
        report.reference_source = fmt::format("{} for {:g} s ({:g} × {:g} s, {} spp), saved as {}", args.ref_integrator, *r.time_s,
                                              args.ref_factor, *args.time_s, stats_spp(*r.stats), ref_path);
    }
    for (const ReportEntry& e : given_entries)
        if (e.image.width != report.reference.width || e.image.height != report.reference.height) {
            print_error(fmt::format("the image '{}' ({}) is {}x{}, but the reference is {}x{}", e.name, e.source.substr(9),
                                    e.image.width, e.image.height, report.reference.width, report.reference.height));
            return 2;
        }
    const std::string reference_path = args.reference ? *args.reference
                                                      : (fs::path(output).parent_path() / (fs::path(output).stem().string() + "-reference.exr")).string();

    for (const std::string& name : integrators) {
        RenderArgs r = base_render_args(args);
        r.integrator = name;
        r.time_s = args.time_s;
        r.seed = seed;
        r.output = (scratch.path / (name + ".exr")).string();
        r.reference = reference_path;
        r.error_log = (scratch.path / (name + ".csv")).string();
        std::vector<std::string> warnings;
        r.warnings = &warnings;
        if (!args.quiet) std::fprintf(stderr, "neumann: compare: rendering with %s for %g s\n", name.c_str(), *args.time_s);
        if (const int rc = run_render(r); rc != 0) return rc;
        ReportEntry e;
        e.name = name;
        e.source = fmt::format("rendered for {:g} s", *args.time_s);
        std::optional<Image> img = read_linear(r.output, "the render", error);
        std::optional<std::vector<ErrorRow>> rows = read_error_log(*r.error_log, error);
        if (!img || !rows) { print_error(error); return 1; }
        e.image = std::move(*img);
        e.curve = std::move(*rows);
        if (!e.curve.empty()) {
            e.spp = e.curve.back().spp;
            e.seconds = e.curve.back().seconds;
        }
        for (const std::string& w : warnings)
            if (w.find("only the last row") != std::string::npos)
            {
                e.warning = "its images between passes lack part of its estimate, so its curve is only the final point";
                if (!e.curve.empty()) e.curve.erase(e.curve.begin(), e.curve.end() - 1);
            }
        report.entries.push_back(std::move(e));
    }
    for (ReportEntry& e : given_entries) report.entries.push_back(std::move(e));

    const Image ref_display = tonemap(report.reference, report.exposure, report.tonemap);
    for (ReportEntry& e : report.entries) {
        e.rel_mse = rel_mse(e.image, report.reference);
        e.mape = mape(e.image, report.reference);
        e.flip = flip(tonemap(e.image, report.exposure, report.tonemap), ref_display);
    }
    if (!write_file_atomically(output, html_report(report), error)) { print_error(error); return 1; }
    if (!args.quiet) {
        std::fprintf(stderr, "neumann: compare: wrote %s\n", fs::absolute(output).string().c_str());
        for (const ReportEntry& e : report.entries)
            std::fprintf(stderr, "  %-10s relMSE %.4g  MAPE %.4g  FLIP %.4g%s\n", e.name.c_str(), e.rel_mse, e.mape, e.flip,
                         e.spp > 0 ? fmt::format("  ({} spp)", e.spp).c_str() : "");
    }
    return 0;
}

}  // namespace neumann
