// Every integrator in one table: its name, what it does, how it is made and the parameters it
// declares. A new algorithm adds one row here and declares its parameters in its own file.
#pragma once
#include <memory>
#include <string>
#include <vector>
#include "integrators/integrator.h"
#include "integrators/params.h"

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

/// The parameter table `neumann info --integrators` prints.
std::string describe_integrators();

}  // namespace neumann
