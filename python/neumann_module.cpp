// The `neumann` Python module: load a scene from a file or a dict, change its camera, materials,
// integrator and parameters, render it with the GIL released (progress callback, cancellation,
// Ctrl-C), and get the image as a NumPy array that views the renderer's own pixels.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "core/parallel.h"
#include "film/io/image_io.h"
#include "film/tonemap.h"
#include "integrators/registry.h"
#include "scene_handle.h"

namespace py = pybind11;
using namespace neumann;
using neumann::python::ParamError;
using neumann::python::SceneError;
using neumann::python::SceneHandle;

namespace {

static_assert(sizeof(Spectrum) == 3 * sizeof(float), "the NumPy view reads pixels as float[3]");

/// A finished render: the image (linear radiance) and what the Python side reads of it.
struct RenderOutput {
    RenderResult result;
    float exposure = 0;  // the scene's film settings at render time, for write() and tonemapped()
    ToneCurve tonemap = ToneCurve::None;
    bool false_color = false;
    py::dict stats;
};

const char* tone_curve_name(ToneCurve c) {
    switch (c) {
        case ToneCurve::None: return "none";
        case ToneCurve::Reinhard: return "reinhard";
        case ToneCurve::Filmic: return "filmic";
    }
    return "none";
}

/// H x W x 3 float32 over an Image's pixels, kept alive by owner.
py::array_t<float> view_of(Image& img, py::handle owner) {
    const auto w = py::ssize_t(img.width), h = py::ssize_t(img.height), f = py::ssize_t(sizeof(float));
    return py::array_t<float>({h, w, py::ssize_t(3)}, {w * 3 * f, 3 * f, f}, reinterpret_cast<float*>(img.pixels.data()), owner);
}

/// An array that owns its Image (a copy the caller made: tonemapped(), read_image()).
py::array_t<float> owning_array(Image img) {
    auto* heap = new Image(std::move(img));
    py::capsule owner(heap, [](void* p) { delete static_cast<Image*>(p); });
    return view_of(*heap, owner);
}

Spectrum to_spectrum(const py::handle& v) {
    if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) return Spectrum(v.cast<float>());
    const auto seq = v.cast<std::vector<float>>();
    if (seq.size() != 3) throw ParamError("expected a number or three numbers (r, g, b)");
    return {seq[0], seq[1], seq[2]};
}

Vec3f to_vec3(const py::handle& v, const char* what) {
    const auto seq = v.cast<std::vector<float>>();
    if (seq.size() != 3) throw ParamError(std::string(what) + " needs three numbers (x, y, z)");
    return {seq[0], seq[1], seq[2]};
}

/// A Python value as `--param` would spell it: True -> "true", 3 -> "3", 0.25 -> "0.25".
std::string param_text(const py::handle& v) {
    if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
    if (py::isinstance<py::str>(v)) return v.cast<std::string>();
    if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) return py::repr(v).cast<std::string>();
    throw ParamError("a parameter value must be a bool, int, float or str, got " + py::repr(v).cast<std::string>());
}

py::object param_to_py(const ParamValue& v) {
    return std::visit([](const auto& x) -> py::object { return py::cast(x); }, v);
}

py::dict progress_dict(const RenderProgress& p) {
    py::dict d;
    d["fraction"] = p.fraction;
    d["elapsed_s"] = p.elapsed_s;
    d["eta_s"] = p.eta_s;
    d["samples_per_second"] = p.samples_per_second;
    d["spp_done"] = p.spp_done;
    d["status"] = p.status;
    return d;
}

py::dict stats_dict(const RenderResult& r, const Scene& scene, const char* integrator) {
    py::dict d;
    d["integrator"] = integrator;
    d["spp"] = r.spp;
    d["seconds"] = r.seconds;
    d["threads"] = thread_count();
    d["rays"] = r.rays;
    d["samples"] = r.samples;
    d["samples_per_second"] = r.seconds > 0 ? double(r.samples) / r.seconds : 0.0;
    d["rays_per_second"] = r.seconds > 0 ? double(r.rays) / r.seconds : 0.0;
    d["invalid_samples"] = r.invalid_samples;
    d["resolution"] = py::make_tuple(scene.camera.width(), scene.camera.height());
    d["accel"] = scene.accel() ? scene.accel()->name() : "none";
    d["accel_build_ms"] = scene.accel_build_ms;
    d["triangles"] = scene.triangle_count();
    d["cancelled"] = r.cancelled;
    for (const auto& [name, value] : r.extra_stats) d[py::str(name)] = value;
    return d;
}

/// Runs the render on its own thread with the GIL released; this thread wakes every 50 ms, takes
/// the GIL, checks for Ctrl-C (signals reach Python only on the main thread) and hands the latest
/// progress to the callback, so the callback always runs on the thread that called render(). A
/// callback returning False, raising, or a KeyboardInterrupt cancels the render, and the callback
/// is not called again while the render winds down; what was raised is raised again once the
/// render has stopped.
py::object render(SceneHandle& h, const py::object& progress, std::optional<int> spp, std::optional<double> time_s,
                  std::optional<uint64_t> seed) {
    if (h.rendering.exchange(true)) throw std::logic_error("the scene is already being rendered");
    struct Reset {
        SceneHandle& h;
        ~Reset() { h.rendering = false; }
    } reset{h};
    SceneHandle::Prepared prep = h.prepare();
    RenderOptions& opt = prep.options;
    if (spp) {
        if (*spp < 0) throw ParamError("spp must be >= 0 (0: only with a time budget)");
        opt.spp = *spp;
    }
    if (time_s) {
        if (!(*time_s > 0)) throw ParamError("time must be > 0 seconds");
        opt.time_budget_s = *time_s;
        if (!spp) opt.spp = 0;
    }
    if (opt.spp == 0 && opt.time_budget_s <= 0) throw ParamError("spp 0 needs a time budget (time=SECONDS)");
    if (seed) opt.seed = *seed;
    h.cancel = false;
    opt.cancel = &h.cancel;

    std::mutex m;
    std::condition_variable cv;
    std::optional<RenderProgress> latest;
    bool done = false;
    opt.progress = [&](const RenderProgress& p) {
        std::lock_guard<std::mutex> lock(m);
        latest = p;
    };
    auto out = std::make_unique<RenderOutput>();
    std::exception_ptr render_error;
    std::optional<py::error_already_set> raised;
    bool declined = false;  // the callback returned False
    const Scene& scene = h.scene();
    {
        py::gil_scoped_release release;
        std::thread worker([&] {
            try {
                out->result = prep.integrator->render(scene, opt);
            } catch (...) {
                render_error = std::current_exception();
            }
            std::lock_guard<std::mutex> lock(m);
            done = true;
            cv.notify_all();
        });
        for (bool finished = false; !finished;) {
            std::optional<RenderProgress> p;
            {
                std::unique_lock<std::mutex> lock(m);
                cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; });
                finished = done;
                p.swap(latest);
            }
            if (raised || declined) continue;  // cancelled already: wait for the render to stop
            py::gil_scoped_acquire acquire;
            try {
                if (PyErr_CheckSignals() != 0) throw py::error_already_set();
                if (p && !progress.is_none()) {
                    const py::object r = progress(progress_dict(*p));
                    if (r.ptr() == Py_False) h.cancel = declined = true;
                }
            } catch (py::error_already_set& e) {
                raised.emplace(std::move(e));
                h.cancel = true;
            }
        }
        worker.join();
    }
    if (raised) throw std::move(*raised);
    if (render_error) std::rethrow_exception(render_error);
    if (!out->result.error.empty()) throw std::runtime_error(out->result.error);
    for (const std::string& w : prep.warnings) out->result.warnings.insert(out->result.warnings.begin(), w);
    out->false_color = prep.integrator->false_color_image();
    out->exposure = out->false_color ? 0.0f : h.settings().exposure;
    out->tonemap = out->false_color ? ToneCurve::None : h.settings().tonemap;
    out->stats = stats_dict(out->result, scene, prep.integrator->name());
    return py::cast(std::move(out));
}

Image display_image(const RenderOutput& o) { return o.false_color ? o.result.image : tonemap(o.result.image, o.exposure, o.tonemap); }

void write_render(const RenderOutput& o, const std::string& path, bool exr_half) {
    std::string ext = path.substr(path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.'));
    for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".exr" && ext != ".pfm" && ext != ".hdr" && ext != ".png")
        throw ParamError("unsupported output format '" + ext + "' for '" + path + "' (expected .exr, .pfm, .hdr or .png)");
    // As the CLI: linear formats keep scene radiance; PNG gets exposure, the tone curve and sRGB.
    ImageWriteOptions options;
    options.exr_half = exr_half;
    std::string error;
    const bool ok = ext == ".png" ? write_image(path, display_image(o), error, options) : write_image(path, o.result.image, error, options);
    if (!ok) throw std::runtime_error(error);
}

py::dict camera_dict(const CameraDesc& d) {
    py::dict c;
    c["position"] = py::make_tuple(d.position.x, d.position.y, d.position.z);
    c["look_at"] = py::make_tuple(d.look_at.x, d.look_at.y, d.look_at.z);
    c["up"] = py::make_tuple(d.up.x, d.up.y, d.up.z);
    c["fov"] = d.fov_deg;
    c["resolution"] = py::make_tuple(d.width, d.height);
    c["aperture_radius"] = d.aperture_radius;
    c["focus_distance"] = d.focus_distance;
    return c;
}

}  // namespace

PYBIND11_MODULE(neumann, m) {
    m.doc() = "neumann: a physically based renderer (docs/python.md)";
    m.attr("__version__") = "0.1.0";
    // Both are ValueErrors; a change refused while rendering (std::logic_error) is a RuntimeError.
    py::register_exception<SceneError>(m, "SceneError", PyExc_ValueError);
    py::register_exception<ParamError>(m, "ParamError", PyExc_ValueError);

    py::class_<RenderOutput>(m, "Render", "A finished (or cancelled) render")
        .def_property_readonly(
            "image", [](py::object self) { return view_of(self.cast<RenderOutput&>().result.image, self); },
            "linear radiance, float32 H x W x 3, a view of the render's own pixels (no copy; writes show in write())")
        .def("tonemapped", [](const RenderOutput& o) { return owning_array(display_image(o)); },
             "exposure and tone curve applied (display-referred, before the sRGB curve): a new array")
        .def("write", &write_render, py::arg("path"), py::arg("exr_half") = false,
             "writes .exr, .pfm, .hdr (linear) or .png (exposure, tone curve, sRGB) as `neumann render` does")
        .def_property_readonly("spp", [](const RenderOutput& o) { return o.result.spp; })
        .def_property_readonly("cancelled", [](const RenderOutput& o) { return o.result.cancelled; })
        .def_property_readonly("warnings", [](const RenderOutput& o) { return o.result.warnings; })
        .def_property_readonly("stats", [](const RenderOutput& o) { return o.stats; },
                               "what `--stats` writes: spp, seconds, rays, samples, ... and the integrator's own counters");

    py::class_<SceneHandle>(m, "Scene", "A loaded scene and the settings it is rendered with")
        .def_property_readonly("file", [](const SceneHandle& h) { return h.scene().file; })
        .def_property_readonly("messages", &SceneHandle::load_messages, "warnings from loading, file:line:col each")
        .def_property("integrator", &SceneHandle::integrator, &SceneHandle::set_integrator,
                      "the integrator that renders; setting it drops the parameters set so far")
        .def_property_readonly(
            "params",
            [](const SceneHandle& h) {
                py::dict d;
                for (const auto& [name, v] : h.params()) d[py::str(name)] = param_to_py(v);
                return d;
            },
            "every parameter of the integrator with the value it would render with")
        .def("set_param", [](SceneHandle& h, const std::string& name, const py::handle& v) { h.set_param(name, param_text(v)); },
             py::arg("name"), py::arg("value"), "as --param NAME=VALUE (the same checks and messages)")
        .def(
            "set_params",
            [](SceneHandle& h, const py::kwargs& kw) {
                for (const auto& [k, v] : kw) h.set_param(k.cast<std::string>(), param_text(v));
            },
            "set_param for each keyword")
        .def_property(
            "spp", [](const SceneHandle& h) { return h.settings().spp; },
            [](SceneHandle& h, int v) {
                if (v < 1) throw ParamError("spp must be >= 1");
                h.settings().spp = v;
            })
        .def_property(
            "seed", [](const SceneHandle& h) { return h.settings().seed; }, [](SceneHandle& h, uint64_t v) { h.settings().seed = v; })
        .def_property(
            "max_depth", [](const SceneHandle& h) { return h.settings().max_depth; },
            [](SceneHandle& h, int v) {
                if (v < 0 || v > (1 << 16)) throw ParamError("max_depth must be in [0, 65536]");
                h.settings().max_depth = v;
            })
        .def_property(
            "sampler", [](const SceneHandle& h) { return std::string(sampler_kind_name(h.settings().sampler)); },
            [](SceneHandle& h, const std::string& v) {
                if (!parse_sampler_kind(v, h.settings().sampler))
                    throw ParamError("unknown sampler '" + v + "' (expected independent, stratified or sobol)");
            })
        .def_property(
            "exposure", [](const SceneHandle& h) { return h.settings().exposure; },
            [](SceneHandle& h, float v) {
                if (!std::isfinite(v)) throw ParamError("exposure must be finite (stops)");
                h.settings().exposure = v;
            })
        .def_property(
            "tonemap", [](const SceneHandle& h) { return std::string(tone_curve_name(h.settings().tonemap)); },
            [](SceneHandle& h, const std::string& v) {
                if (!parse_tone_curve(v, h.settings().tonemap))
                    throw ParamError("unknown tonemap '" + v + "' (expected none, linear, reinhard, filmic or aces)");
            })
        .def_property_readonly("camera", [](const SceneHandle& h) { return camera_dict(h.scene().camera.desc()); })
        .def(
            "set_camera",
            [](SceneHandle& h, const py::kwargs& kw) {
                CameraDesc d = h.scene().camera.desc();
                for (const auto& [key, v] : kw) {
                    const std::string k = key.cast<std::string>();
                    if (k == "position") d.position = to_vec3(v, "position");
                    else if (k == "look_at") d.look_at = to_vec3(v, "look_at");
                    else if (k == "up") d.up = to_vec3(v, "up");
                    else if (k == "fov") d.fov_deg = v.cast<float>();
                    else if (k == "aperture_radius") d.aperture_radius = v.cast<float>();
                    else if (k == "focus_distance") d.focus_distance = v.cast<float>();
                    else if (k == "resolution") {
                        const auto wh = v.cast<std::vector<int>>();
                        if (wh.size() != 2) throw ParamError("resolution needs (width, height)");
                        d.width = wh[0];
                        d.height = wh[1];
                    } else
                        throw ParamError("unknown camera key '" + k +
                                         "' (position, look_at, up, fov, resolution, aperture_radius, focus_distance)");
                }
                h.set_camera(d);
            },
            "changes the camera: position, look_at, up, fov, resolution=(w, h), aperture_radius, focus_distance")
        .def_property(
            "resolution", [](const SceneHandle& h) { return py::make_tuple(h.scene().camera.width(), h.scene().camera.height()); },
            [](SceneHandle& h, const std::pair<int, int>& wh) {
                CameraDesc d = h.scene().camera.desc();
                d.width = wh.first;
                d.height = wh.second;
                h.set_camera(d);
            })
        .def_property_readonly("materials", &SceneHandle::material_names)
        .def("albedo", [](const SceneHandle& h, const std::string& name) {
            const Spectrum a = h.albedo(name);
            return py::make_tuple(a.r, a.g, a.b);
        })
        .def("set_albedo", [](SceneHandle& h, const std::string& name, const py::handle& v) { h.set_albedo(name, to_spectrum(v)); },
             py::arg("material"), py::arg("albedo"), "a number or (r, g, b): diffuse, plastic and Phong (diffuse colour) materials")
        .def("set_material", [](SceneHandle& h, const std::string& name, const py::dict& d) {
                const std::string text = py::module_::import("json").attr("dumps")(d, py::arg("indent") = 1).cast<std::string>();
                h.set_material(name, text);
            },
             py::arg("material"), py::arg("definition"),
             "replaces the material's BSDF with a scene-file material object, e.g. {'type': 'plastic', "
             "'albedo': [0.8, 0.1, 0.1], 'roughness': 0.2}; checked by the scene reader (SceneError with line:col)")
        .def("material_type", &SceneHandle::material_type, py::arg("material"), "the kind of the material's BSDF")
        .def_property_readonly("triangles", [](const SceneHandle& h) { return h.scene().triangle_count(); })
        .def_property_readonly("spheres", [](const SceneHandle& h) { return h.scene().spheres.size(); })
        .def_property_readonly("lights", [](const SceneHandle& h) { return h.scene().lights.size(); })
        .def("render", &render, py::arg("progress") = py::none(), py::arg("spp") = py::none(), py::arg("time") = py::none(),
             py::arg("seed") = py::none(),
             "renders with the GIL released; progress(dict) is called on this thread, returning False cancels")
        .def("cancel", [](SceneHandle& h) { h.cancel = true; }, "stops a render running in another thread (its finished passes are kept)");

    m.def("load", &SceneHandle::load, py::arg("path"), py::arg("accel") = "bvh",
          "loads a .json, .pbrt or .xml scene; raises SceneError (file:line:col) when it has errors");
    m.def(
        "from_json",
        [](const std::string& text, const std::string& base_dir, const std::string& name, const std::string& accel) {
            return SceneHandle::from_json(text, name, base_dir, accel);
        },
        py::arg("text"), py::arg("base_dir") = ".", py::arg("name") = "<string>", py::arg("accel") = "bvh");
    m.def(
        "from_dict",
        [](const py::dict& d, const std::string& base_dir, const std::string& name, const std::string& accel) {
            // Indented, so that the line:col of a message points at one key of the dict's JSON.
            const std::string text = py::module_::import("json").attr("dumps")(d, py::arg("indent") = 1).cast<std::string>();
            return SceneHandle::from_json(text, name, base_dir, accel);
        },
        py::arg("scene"), py::arg("base_dir") = ".", py::arg("name") = "<dict>", py::arg("accel") = "bvh",
        "a scene written as the JSON format's dict (docs/SCENE_FORMAT.md)");
    m.def("integrators", &integrator_names);
    m.def("describe_integrators", &describe_integrators, "the table `neumann info --integrators` prints");
    m.def("set_threads", &set_thread_count, py::arg("n"), "worker threads for renders (0: every core)");
    m.def("threads", &thread_count);
    m.def(
        "read_image",
        [](const std::string& path) {
            Diagnostics diag;
            std::optional<Image> img = read_image(path, diag);
            if (!img) throw std::runtime_error(diag.to_string());
            return owning_array(std::move(*img));
        },
        py::arg("path"), "reads .exr, .pfm, .hdr, .png, .jpg (8-bit decoded from sRGB) as float32 H x W x 3");
}
