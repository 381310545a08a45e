// What a Python `neumann.Scene` holds: a loaded scene, the render settings its file asked for and
// the changes made to them since. It knows nothing of Python (neumann_module.cpp binds it); every
// check is the renderer's own (scene_file/, integrators/params.h, integrators/registry.h), so a
// value refused here is refused with the same words by the scene file or by `--param`.
#pragma once
#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "integrators/integrator.h"
#include "integrators/params.h"
#include "scene_file/scene_file.h"

namespace neumann::python {

/// A scene that does not load; the message is every diagnostic, "file:line:col: error: ...".
struct SceneError : std::runtime_error {
    using std::runtime_error::runtime_error;
};
/// A parameter, integrator or setting that is refused (neumann.ParamError, a ValueError).
struct ParamError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

class SceneHandle {
  public:
    static SceneHandle load(const std::string& path, const std::string& accel);
    /// JSON text in memory; base_dir resolves relative paths, name labels the messages.
    static SceneHandle from_json(std::string_view text, const std::string& name, const std::string& base_dir,
                                 const std::string& accel);

    const Scene& scene() const { return *loaded_.scene; }
    RenderSettings& settings() { return loaded_.settings; }
    const RenderSettings& settings() const { return loaded_.settings; }
    /// What loading said besides errors (warnings and notes, one line each).
    const std::vector<std::string>& load_messages() const { return load_messages_; }

    const std::string& integrator() const { return integrator_; }
    /// Picks the integrator that renders; the parameters set so far are dropped (they belong to
    /// the one before). The scene file's block applies only to its own type, as with --integrator.
    void set_integrator(const std::string& name);
    /// name=text, checked against the integrator's declaration like `--param NAME=VALUE`.
    void set_param(const std::string& name, const std::string& text);
    /// The value of every parameter of the integrator as it would render now.
    std::vector<std::pair<std::string, ParamValue>> params() const;

    /// Changes the camera; resolution in [1, 16384] as --resolution, fov in (0, 180).
    void set_camera(const CameraDesc& desc);
    std::vector<std::string> material_names() const;
    /// The diffuse albedo of a diffuse (Lambert) or plastic material, the diffuse colour of a Phong one.
    Spectrum albedo(const std::string& material) const;
    void set_albedo(const std::string& material, Spectrum albedo);
    /// Replaces the material's BSDF with one written as the scene format's material object (JSON
    /// text), read by the scene reader itself: its messages, with "material NAME:line:col", come
    /// back as a SceneError. The material's texture maps (albedo, normal, bump, alpha) stay.
    void set_material(const std::string& material, std::string_view json_text);
    /// The kind of the material's BSDF ("diffuse", "plastic", "rough dielectric", ...).
    std::string material_type(const std::string& material) const;

    /// The integrator made with its checked parameters and the options the settings ask for.
    struct Prepared {
        std::unique_ptr<Integrator> integrator;
        RenderOptions options;
        std::vector<std::string> warnings;
    };
    Prepared prepare() const;

    /// Set while a render runs (changes are refused then); cancel() stops that render.
    std::atomic<bool> rendering{false};
    std::atomic<bool> cancel{false};

    SceneHandle(SceneHandle&& o) noexcept;

  private:
    SceneHandle() = default;
    static SceneHandle from_loaded(LoadedScene loaded, Diagnostics& diag);
    void check_not_rendering() const;
    Material& material(const std::string& name);
    const Material& material(const std::string& name) const;

    LoadedScene loaded_;
    std::vector<std::string> load_messages_;
    std::string integrator_;
    std::vector<std::string> overrides_;  // NAME=VALUE, in the order they were set
};

}  // namespace neumann::python
