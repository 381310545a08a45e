// The options block of a pbrt-v4 file, before WorldBegin: Camera, Film, Sampler, PixelFilter and
// Integrator, mapped to neumann's camera and RenderSettings.
#include <cmath>
#include <filesystem>

#include "scene_file/pbrt/importer.h"

namespace neumann::pbrt {

namespace {

IntegratorParamEntry integrator_entry(const std::string& name, double value, const Param& from) {
    IntegratorParamEntry e;
    e.name = name;
    e.value = value;
    e.key_loc = e.value_loc = from.loc;
    return e;
}

}  // namespace

void Importer::camera(const std::string& type, ParamSet& ps, const SourceLoc& at) {
    camera_.present = true;
    camera_.type = type;
    camera_.loc = at;
    if (auto inv = gs_.ctm.matrix().inverse()) camera_.camera_to_world = Transform(*inv, gs_.ctm.matrix());
    else diag_.error(at, "Camera: the current transform is singular");
    named_coordinate_systems_["camera"] = camera_.camera_to_world;
    if (type == "realistic" || type == "spherical") {
        diag_.error(at, "camera \"" + type + "\" is not supported (neumann has perspective, thin-lens and orthographic cameras)");
        return;
    }
    if (type != "perspective" && type != "orthographic") {
        diag_.error(at, "unknown camera type \"" + type + "\" (expected perspective, orthographic, realistic or spherical)");
        return;
    }
    if (type == "perspective") {
        camera_.fov = ps.get_float("fov", 90, diag_);
        if (!(camera_.fov > 0 && camera_.fov < 180)) {
            diag_.error(ps.peek("fov")->loc, "'fov' must be in (0, 180) degrees, got " + fmt(camera_.fov));
            camera_.fov = 90;
        }
    }
    camera_.lens_radius = ps.get_float("lensradius", 0, diag_);
    if (type == "orthographic" && camera_.lens_radius > 0) {
        diag_.warning(ps.peek("lensradius")->loc, "an orthographic camera with a lens is not supported; it is rendered in focus");
        camera_.lens_radius = 0;
    }
    camera_.focal_distance = ps.get_float("focaldistance", 1e6f, diag_);
    if (camera_.lens_radius < 0) diag_.error(ps.peek("lensradius")->loc, "'lensradius' must not be negative");
    if (!(camera_.focal_distance > 0)) diag_.error(ps.peek("focaldistance")->loc, "'focaldistance' must be positive");
    if (const Param* p = ps.find("screenwindow")) {
        if (ParamSet::expect_type(*p, "float", diag_)) {
            if (p->numbers.size() != 4) diag_.error(p->loc, "'screenwindow' needs 4 numbers: x0 x1 y0 y1");
            else camera_.screen_window = std::vector<float>(p->numbers.begin(), p->numbers.end());
        }
    }
    // Motion blur is not rendered; a shutter that is open at all renders the same frame.
    ps.find("shutteropen");
    ps.find("shutterclose");
    ps.warn_unused("camera \"" + type + "\"", diag_);
}

void Importer::make_camera() {
    CameraDesc d;
    d.width = camera_.width;
    d.height = camera_.height;
    const Transform& c = camera_.camera_to_world;
    d.position = c.point({0, 0, 0});
    const Vec3f forward = normalize(c.vector({0, 0, 1})), up = normalize(c.vector({0, 1, 0}));
    const Vec3f right = c.vector({1, 0, 0});
    d.look_at = d.position + forward;
    d.up = up;
    // pbrt's raster x follows camera-space +x; neumann's follows forward x up unless mirrored.
    d.mirrored = dot(right, cross(forward, up)) < 0;
    // pbrt's orthographic camera sees screen space [-1, 1] on the shorter axis, in camera-space units.
    const bool ortho = camera_.type == "orthographic";
    float tan_half = ortho ? 1.0f : std::tan(radians(camera_.fov) * 0.5f);
    if (camera_.screen_window) {
        const std::vector<float>& w = *camera_.screen_window;
        const float aspect = float(d.width) / float(d.height);
        // A centred window with the image's aspect is a zoom; anything else would shear the frustum.
        const float half_x = 0.5f * (w[1] - w[0]), half_y = 0.5f * (w[3] - w[2]);
        const bool centred = std::abs(w[0] + w[1]) <= 1e-5f * half_x && std::abs(w[2] + w[3]) <= 1e-5f * half_y;
        if (half_x > 0 && half_y > 0 && centred && std::abs(half_x / half_y - aspect) <= 1e-3f * aspect) {
            tan_half *= aspect >= 1 ? half_y : half_x;  // fov spans [-1, 1] on the shorter axis
        } else {
            diag_.warning(camera_.loc, "a 'screenwindow' that is off-centre or of another aspect than the image is not "
                                       "supported; the default window is used");
        }
    }
    if (ortho) {
        d.projection = Projection::Orthographic;
        // Camera-space units are world units scaled by the camera transform (uniformly, we assume).
        d.ortho_extent = 2 * tan_half * length(c.vector({0, 1, 0}));
    } else {
        d.fov_deg = 2 * std::atan(tan_half) * 180.0f / pi;
    }
    if (camera_.lens_radius > 0) {
        d.aperture_radius = camera_.lens_radius;
        d.focus_distance = camera_.focal_distance;
    }
    scene_.camera = Camera(d);
}

void Importer::film(const std::string& type, ParamSet& ps, const SourceLoc& at) {
    if (type != "rgb") {
        if (type == "gbuffer" || type == "spectral")
            diag_.warning(at, "film \"" + type + "\" is rendered as an \"rgb\" film (linear sRGB, no extra channels)");
        else diag_.error(at, "unknown film type \"" + type + "\" (expected rgb, gbuffer or spectral)");
    }
    camera_.width = ps.get_int("xresolution", 1280, diag_);
    camera_.height = ps.get_int("yresolution", 720, diag_);
    for (const char* key : {"xresolution", "yresolution"}) {
        const int v = std::string(key) == "xresolution" ? camera_.width : camera_.height;
        if (v < 1 || v > 16384) {
            diag_.error(ps.peek(key)->loc, std::string("'") + key + "' must be in [1, 16384], got " + std::to_string(v));
            camera_.width = camera_.height = 64;
        }
    }
    std::string file = ps.get_string("filename", "pbrt.exr", diag_);
    std::string ext = std::filesystem::path(file).extension().string();
    for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    if (ext != ".exr" && ext != ".pfm" && ext != ".hdr" && ext != ".png") {
        const std::string replaced = std::filesystem::path(file).replace_extension(".exr").string();
        diag_.warning(ps.peek("filename")->loc, "images of type '" + ext + "' cannot be written; writing '" + replaced + "' instead");
        file = replaced;
    }
    settings_.output = file;
    if (const Param* p = ps.find("cropwindow")) {
        if (ParamSet::expect_type(*p, "float", diag_)) {
            const auto& n = p->numbers;
            if (n.size() != 4 || !(n[0] >= 0 && n[0] < n[1] && n[1] <= 1 && n[2] >= 0 && n[2] < n[3] && n[3] <= 1))
                diag_.error(p->loc, "'cropwindow' needs 4 numbers x0 x1 y0 y1 with 0 <= x0 < x1 <= 1 and 0 <= y0 < y1 <= 1");
            else settings_.crop = {float(n[0]), float(n[1]), float(n[2]), float(n[3])};
        }
    }
    const float max_component = ps.get_float("maxcomponentvalue", infinity, diag_);
    if (std::isfinite(max_component) && max_component > 0) settings_.clamp = max_component;
    // Imaging ratio exposuretime * iso / 100 (pbrt-v4's default sensor): only 1 is the same image.
    const float iso = ps.get_float("iso", 100, diag_), exposure = ps.get_float("exposuretime", 1, diag_);
    if (iso * exposure != 100) diag_.warning(at, "film 'iso' and 'exposuretime' (imaging ratio " + fmt(iso * exposure / 100) +
                                                     ") are not applied; the image is radiance");
    const std::string sensor = ps.get_string("sensor", "cie1931", diag_);
    if (sensor != "cie1931") diag_.warning(ps.peek("sensor")->loc, "film sensor \"" + sensor + "\" is not supported; the image is linear sRGB");
    if (ps.get_float("whitebalance", 0, diag_) != 0) diag_.warning(ps.peek("whitebalance")->loc, "film 'whitebalance' is not supported");
    // Precision and bookkeeping choices that leave the pixels' values alone.
    ps.find("savefp16");
    ps.find("diagonal");
    ps.find("writefp16");
    ps.warn_unused("film \"" + type + "\"", diag_);
}

void Importer::sampler(const std::string& type, ParamSet& ps, const SourceLoc& at) {
    // Every sampler converges to the same image; ours are independent, stratified and Sobol.
    if (type == "independent") settings_.sampler = SamplerKind::Independent;
    else if (type == "stratified") settings_.sampler = SamplerKind::Stratified;
    else if (type == "sobol" || type == "zsobol" || type == "paddedsobol" || type == "halton" || type == "pmj02bn")
        settings_.sampler = SamplerKind::Sobol;
    else {
        diag_.error(at, "unknown sampler \"" + type + "\" (expected independent, stratified, sobol, zsobol, paddedsobol, halton or pmj02bn)");
        return;
    }
    if (type == "stratified") {
        const int x = ps.get_int("xsamples", 4, diag_), y = ps.get_int("ysamples", 4, diag_);
        ps.find("jitter");
        if (x < 1 || y < 1) diag_.error(at, "'xsamples' and 'ysamples' must be at least 1");
        else settings_.spp = x * y;
    } else {
        const int spp = ps.get_int("pixelsamples", 16, diag_);
        if (spp < 1 || spp > (1 << 24)) diag_.error(ps.peek("pixelsamples") ? ps.peek("pixelsamples")->loc : at, "'pixelsamples' must be in [1, 16777216]");
        else settings_.spp = spp;
    }
    const int seed = ps.get_int("seed", 0, diag_);
    if (seed < 0) diag_.error(ps.peek("seed")->loc, "'seed' must not be negative");
    else if (ps.peek("seed")) settings_.seed = uint64_t(seed);
    ps.find("randomization");  // how the samples are scrambled, not what they converge to
    ps.warn_unused("sampler \"" + type + "\"", diag_);
}

void Importer::pixel_filter(const std::string& type, ParamSet& ps, const SourceLoc& at) {
    if (type == "box") {
        settings_.filter = FilterKind::Box;
        const float r = ps.get_float("xradius", 0.5f, diag_), ry = ps.get_float("yradius", 0.5f, diag_);
        if (r != 0.5f || ry != 0.5f) diag_.warning(at, "box filter radii other than 0.5 are not supported; using 0.5");
    } else if (type == "gaussian") {
        settings_.filter = FilterKind::Gaussian;
        const float r = ps.get_float("xradius", 1.5f, diag_), ry = ps.get_float("yradius", 1.5f, diag_);
        const float sigma = ps.get_float("sigma", 0.5f, diag_);
        if (r != 1.5f || ry != 1.5f || sigma != 0.5f)
            diag_.warning(at, "Gaussian filter: only radius 1.5 and sigma 0.5 (pbrt's defaults) are supported; using them");
    } else if (type == "triangle" || type == "mitchell" || type == "sinc") {
        settings_.filter = FilterKind::Gaussian;
        for (const char* k : {"xradius", "yradius", "B", "C", "tau"}) ps.find(k);
        diag_.warning(at, "filter \"" + type + "\" is not supported; using the Gaussian filter (sigma 0.5, radius 1.5)");
    } else {
        diag_.error(at, "unknown filter \"" + type + "\" (expected box, gaussian, triangle, mitchell or sinc)");
        return;
    }
    ps.warn_unused("filter \"" + type + "\"", diag_);
}

void Importer::integrator(const std::string& type, ParamSet& ps, const SourceLoc& at) {
    settings_.integrator_loc = at;
    settings_.integrator_params.clear();
    // pbrt's maxdepth counts scattering events, as our max_depth does.
    const int depth = ps.get_int("maxdepth", 5, diag_);
    if (depth < 0) diag_.error(ps.peek("maxdepth")->loc, "'maxdepth' must not be negative");
    else settings_.max_depth = depth;
    if (ps.get_bool("regularize", false, diag_)) diag_.warning(ps.peek("regularize")->loc, "'regularize' is not supported; paths are not regularised");
    if (type == "path" || type == "volpath" || type == "simplepath" || type == "simplevolpath" || type == "randomwalk") {
        // Without media all of these estimate the same image; ours samples lights by power rather than
        // pbrt's light BVH, which changes noise only.
        settings_.integrator = "path";
        ps.find("lightsampler");
        ps.find("samplelights");
        ps.find("samplebsdf");
    } else if (type == "bdpt") {
        settings_.integrator = "bdpt";
        ps.find("lightsampler");
        if (ps.get_bool("visualizestrategies", false, diag_) || ps.get_bool("visualizeweights", false, diag_))
            diag_.warning(at, "bdpt 'visualizestrategies'/'visualizeweights' are not supported; use --write-strategies");
    } else if (type == "lightpath") {
        settings_.integrator = "light";
    } else if (type == "sppm") {
        settings_.integrator = "sppm";
        // Our --spp counts SPPM iterations.
        settings_.spp = ps.get_int("iterations", 64, diag_);
        if (const Param* p = ps.find("photonsperiteration"); p && ParamSet::expect_type(*p, "integer", diag_) && p->numbers[0] > 0)
            settings_.integrator_params.push_back(integrator_entry("photons", p->numbers[0], *p));
        if (const Param* p = ps.find("radius"); p && ParamSet::expect_type(*p, "float", diag_))
            settings_.integrator_params.push_back(integrator_entry("radius", p->numbers[0], *p));
        ps.find("seed");
    } else if (type == "mlt") {
        settings_.integrator = "pssmlt";
        if (const Param* p = ps.find("mutationsperpixel"); p && ParamSet::expect_type(*p, "integer", diag_)) settings_.spp = int(p->numbers[0]);
        for (const char* k : {"bootstrapsamples", "chains", "largestepprobability", "sigma"})
            if (const Param* p = ps.find(k)) diag_.warning(p->loc, std::string("mlt '") + k + "' is not passed on; the integrator's own default is used");
    } else if (type == "ambientocclusion") {
        settings_.integrator = "ao";
        if (const Param* p = ps.find("maxdistance"); p && ParamSet::expect_type(*p, "float", diag_))
            settings_.integrator_params.push_back(integrator_entry("ao_distance", p->numbers[0], *p));
        ps.find("cossample");
    } else {
        diag_.error(at, "integrator \"" + type + "\" is not supported (supported: path, volpath, bdpt, lightpath, sppm, mlt, ambientocclusion)");
        return;
    }
    ps.warn_unused("integrator \"" + type + "\"", diag_);
}

}  // namespace neumann::pbrt
