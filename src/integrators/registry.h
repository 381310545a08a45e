// Every integrator in one table: its name, what it does, how it is made and the parameters it
// declares. A new algorithm adds one row here and declares its parameters in its own file.
#pragma once
#include <memory>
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
};

const std::vector<IntegratorEntry>& integrator_table();
/// The row with that name, or nullptr.
const IntegratorEntry* find_integrator(const std::string& name);

/// Empty when the integrator can render through this camera; else why not. Integrators that join
/// light paths to the camera (light, bdpt, vcm, bpm, and the MLT methods over BDPT) need a camera
/// that a surface point can be connected to, which an orthographic one is not (scene/camera.h).
std::string camera_support_error(const std::string& integrator, const Camera& camera);

/// The parameter table `neumann info --integrators` prints.
std::string describe_integrators();

}  // namespace neumann
