// `neumann compare SCENE --integrators a,b,... --time T`: renders the scene with each integrator
// for the same wall time, in this process and through run_render (the `render` command itself,
// with --reference and --error-log for the curves), then writes one self-contained HTML report.
#pragma once
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace neumann {

struct CompareArgs {
    std::string scene;
    std::string integrators;                  // comma-separated
    std::optional<double> time_s;             // seconds of rendering per integrator
    std::optional<std::string> reference;     // linear image; rendered when absent
    std::string ref_integrator = "bdpt";
    double ref_factor = 4;                    // the reference renders for ref_factor x time_s
    std::optional<std::string> images;        // name=file,... used instead of rendering
    std::string output;                       // default: <scene name>-compare.html
    std::optional<std::string> resolution;
    std::optional<int> threads;
    std::optional<uint64_t> seed;
    bool quiet = false;
    const std::atomic<bool>* cancel = nullptr;
    std::atomic<bool>* rendering = nullptr;
};

/// Declares the subcommand and its options on app.
CLI::App* add_compare_command(CLI::App& app, CompareArgs& args);

/// The process exit code: 0, 1 (a render or a write failed), 2 (bad input), 130 (Ctrl-C).
int run_compare(const CompareArgs& args);

}  // namespace neumann
