// Every integrator in one table: its name, what it does, how it is made and the parameters it
// declares. A new algorithm adds one row here and declares its parameters in its own file.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include "integrators/integrator.h"
#include "integrators/params.h"
#include "scene/camera.h"

namespace neumann {

struct IntegratorEntry {
    const char* name;
    const char* description;  // one line
    std::unique_ptr<Integrator> (*make)(const ParamSet& params);
    ParamSpec (*params)();
    bool uses_max_depth;      // reads RenderOptions::max_depth (scene "max_depth", --max-depth)
    /// Joins light-path vertices to the lens (light tracing, BDPT's t = 1, the methods over BDPT):
    /// it needs a camera a surface point can be connected to (camera_support_error).
    bool connects_to_camera = false;
};

const std::vector<IntegratorEntry>& integrator_table();
/// The row with that name, or nullptr.
const IntegratorEntry* find_integrator(const std::string& name);

/// Empty when the integrator can render through this camera; else why not. Integrators that join
/// light paths to the camera (IntegratorEntry::connects_to_camera) need a camera that a surface
/// point can be connected to, which an orthographic one is not (scene/camera.h).
std::string camera_support_error(const std::string& integrator, const Camera& camera);

/// Applies one `--param NAME=VALUE` override, checked against entry's declaration (the same
/// checks as a scene file's integrator block). On failure returns false and sets error to the
/// message that follows "--param " ("NAME=VALUE: unknown parameter ..." or "must look like ...").
bool apply_param_override(const IntegratorEntry& entry, const std::string& name_eq_value, ParamSet& params,
                          std::string& error);

/// The parameters of the integrator that will run. A scene's integrator block is always checked
/// against the declaration of its own "type" (a typo is an error whatever the command line says);
/// its values are used only when that type runs, and ignored with a warning when `chosen` is
/// another (as pbrt-v4 and Mitsuba use a block for its own type only). The overrides
/// (NAME=VALUE, as `--param` takes them) come last and are checked against the integrator that
/// runs. Nothing when the block has errors (in diag, at their locations) or an override is bad
/// (error, as apply_param_override words it).
std::optional<ParamSet> integrator_params(const RenderSettings& s, const std::string& chosen, const IntegratorEntry& entry,
                                          const std::vector<std::string>& overrides, Diagnostics& diag,
                                          std::string& error);

/// The value of every parameter of spec, in the declaration's order.
std::vector<std::pair<std::string, ParamValue>> param_values(const ParamSpec& spec, const ParamSet& p);

/// The parameter table `neumann info --integrators` prints.
std::string describe_integrators();

}  // namespace neumann
