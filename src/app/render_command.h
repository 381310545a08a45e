// The two commands of the neumann executable; each returns the process exit code
// (0 success, 1 failure while rendering or writing, 2 bad input, 130 interrupted by Ctrl-C).
#pragma once
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace neumann {

class ProcessGroup;

struct RenderArgs {
    std::string scene;
    std::string output;              // default: the scene's name with .png beside the working folder
    std::optional<std::string> integrator, resolution, accel, sampler, stats, write_strategies, write_techniques, crop, aov;
    std::optional<std::string> checkpoint, resume;  // checkpoint file to write; one to continue from
    std::optional<double> checkpoint_every_s;
    std::optional<int> spp, threads, max_depth;
    std::optional<uint64_t> seed;
    std::vector<std::string> params;  // NAME=VALUE, checked against the integrator's declaration
    std::vector<std::string> defines; // -D NAME=VALUE: a Mitsuba scene's <default> values
    std::optional<double> time_s, clamp;
    std::optional<std::string> reference, error_log;  // errors against a reference after every pass
    std::optional<double> partial_every_s;            // --write-partial-images SECONDS
    std::optional<std::string> dump_rays;             // PREFIX: PREFIX.closest.nrays, PREFIX.shadow.nrays
    int dump_rays_every = 16;                          // keep about one ray in this many
    std::optional<std::string> serve;                 // HOST:PORT of the live preview
    bool serve_remote = false;                        // let serve be a non-loopback address
    bool quiet = false;
    std::vector<std::string>* warnings = nullptr;  // if set, also given the warnings printed
    const std::atomic<bool>* cancel = nullptr;   // set by the first Ctrl-C
    std::atomic<bool>* rendering = nullptr;      // set once loading is over and rendering begins
    /// The processes of `mpirun -np N` rendering this image together (docs/distributed.md);
    /// nullptr: this one alone. Only rank 0 reports progress and writes files.
    const ProcessGroup* group = nullptr;
};

struct InfoArgs {
    std::string scene;                // may be empty with integrators
    bool integrators = false;         // list every integrator with its parameters
    std::string accel = "bvh";        // with accel_stats: a comma-separated list
    bool accel_stats = false;         // the shape of each structure in accel (histograms, SAH, memory)
};

int run_render(const RenderArgs& args);
int run_info(const InfoArgs& args);

}  // namespace neumann
