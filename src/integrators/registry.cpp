// Name -> integrator. New algorithms add one line here.
#include "integrators/bdpt.h"
#include "integrators/debug_views.h"
#include "integrators/light_tracer.h"
#include "integrators/path.h"

namespace neumann {

std::unique_ptr<Integrator> make_integrator(const std::string& name) {
    if (name == "path") return std::make_unique<PathIntegrator>();
    if (name == "light") return std::make_unique<LightTracerIntegrator>();
    if (name == "bdpt") return std::make_unique<BdptIntegrator>();
    if (name == "ao") return std::make_unique<AoIntegrator>();
    if (name == "normals") return std::make_unique<NormalsIntegrator>();
    if (name == "albedo") return std::make_unique<AlbedoIntegrator>();
    return nullptr;
}

std::vector<std::string> integrator_names() { return {"path", "light", "bdpt", "ao", "normals", "albedo"}; }

}  // namespace neumann
