// pbrt-v4 lights: point, spot, distant, infinite (constant or an equal-area square image,
// resampled to our latitude-longitude map) and diffuse area lights. pbrt-v4 scales an emitter's
// spectrum to luminance 1 before its 'scale'; RGB values come through as written, blackbodies
// with luminance 'scale' (spectra.h).
#include <cmath>

#include "film/io/image_io.h"
#include "scene_file/pbrt/importer.h"
#include "scene_file/pbrt/spectra.h"

namespace neumann::pbrt {

namespace {

/// Clarberg's equal-area mapping of the unit sphere onto [0, 1]^2 ("Fast Equal-Area Mapping of
/// the (Hemi)Sphere using SIMD", JGT 13(3), 2008): +z at the centre, -z at the corners. pbrt-v4
/// stores environment maps this way.
Vec2f equal_area_square(const Vec3f& d) {
    const float x = std::abs(d.x), y = std::abs(d.y), z = std::abs(d.z);
    const float r = std::sqrt(std::max(0.0f, 1 - z));
    const float a = std::max(x, y), b = std::min(x, y);
    float phi = a == 0 ? 0 : std::atan(b / a) * (2 / pi);  // in [0, 1/2]
    if (x < y) phi = 1 - phi;
    float v = phi * r, u = r - v;
    if (d.z < 0) {
        std::swap(u, v);
        u = 1 - u;
        v = 1 - v;
    }
    u = std::copysign(u, d.x);
    v = std::copysign(v, d.y);
    return {0.5f * (u + 1), 0.5f * (v + 1)};
}

Spectrum bilinear_clamped(const Image& img, float x, float y) {
    x = std::clamp(x - 0.5f, 0.0f, float(img.width - 1));
    y = std::clamp(y - 0.5f, 0.0f, float(img.height - 1));
    const int x0 = int(x), y0 = int(y), x1 = std::min(x0 + 1, img.width - 1), y1 = std::min(y0 + 1, img.height - 1);
    const float fx = x - float(x0), fy = y - float(y0);
    return (img.at(x0, y0) * (1 - fx) + img.at(x1, y0) * fx) * (1 - fy) + (img.at(x0, y1) * (1 - fx) + img.at(x1, y1) * fx) * fy;
}

/// Our equirectangular map (2n x n) of an equal-area square map (n x n) seen through
/// light_to_world: each texel looks up the direction it stands for.
Image latlong_from_equal_area(const Image& square, const Transform& light_to_world) {
    const int n = square.width;
    Image out(2 * n, n);
    const Transform world_to_light = light_to_world.inverse();
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            const Vec2f uv{(float(x) + 0.5f) / float(out.width), (float(y) + 0.5f) / float(out.height)};
            const Vec3f d = normalize(world_to_light.vector(EnvironmentLight::uv_to_direction(uv)));
            const Vec2f st = equal_area_square(d);
            out.at(x, y) = bilinear_clamped(square, st.x * float(n), st.y * float(n));
        }
    return out;
}

}  // namespace

void Importer::light_source(const std::string& type, ParamSet& ps, const SourceLoc& at) {
    const std::string what = "light \"" + type + "\"";
    const float scale = ps.get_float("scale", 1, diag_);
    const float power = ps.get_float("power", -1, diag_);
    if (type == "point") {
        Spectrum I = spectrum_param(ps, "I", Spectrum(1.0f), SpectrumUse::Illuminant) * scale;
        const Vec3f from = ps.get_point3("from", diag_).value_or(Vec3f(0.0f));
        if (power > 0) I = I * (power / (4 * pi));
        scene_.lights.push_back(PointLight{gs_.ctm.point(from), I});
    } else if (type == "spot") {
        Spectrum I = spectrum_param(ps, "I", Spectrum(1.0f), SpectrumUse::Illuminant) * scale;
        const Vec3f from = ps.get_point3("from", diag_).value_or(Vec3f(0.0f));
        const Vec3f to = ps.get_point3("to", diag_).value_or(Vec3f(0, 0, 1));
        const float cone = ps.get_float("coneangle", 30, diag_), delta = ps.get_float("conedelta", 5, diag_);
        if (!(cone > 0 && cone <= 180)) { diag_.error(at, what + ": 'coneangle' must be in (0, 180], got " + fmt(cone)); return; }
        const Vec3f dir = gs_.ctm.vector(to - from);
        if (length_squared(dir) == 0) { diag_.error(at, what + ": 'from' and 'to' coincide"); return; }
        const float start = std::clamp(cone - delta, 0.0f, cone);
        if (power > 0) {
            const float cos_start = std::cos(radians(start)), cos_end = std::cos(radians(cone));
            I = I * (power / (two_pi * ((1 - cos_start) + (cos_start - cos_end) / 2)));
        }
        scene_.lights.push_back(make_spot(gs_.ctm.point(from), normalize(dir), cone, start, I));
    } else if (type == "distant") {
        const Spectrum L = spectrum_param(ps, "L", Spectrum(1.0f), SpectrumUse::Illuminant) * scale;
        const Vec3f from = ps.get_point3("from", diag_).value_or(Vec3f(0.0f));
        const Vec3f to = ps.get_point3("to", diag_).value_or(Vec3f(0, 0, 1));
        const Vec3f dir = gs_.ctm.vector(to - from);
        if (length_squared(dir) == 0) { diag_.error(at, what + ": 'from' and 'to' coincide"); return; }
        if (power > 0) diag_.warning(ps.peek("power")->loc, what + ": 'power' is not supported; 'L' and 'scale' are used as given");
        DirectionalLight d{};
        d.direction = normalize(dir);  // from -> to is the way the light travels
        d.irradiance = L;
        scene_.lights.push_back(d);
    } else if (type == "infinite") {
        const std::string file = ps.get_string("filename", "", diag_);
        if (!file.empty() && ps.peek("L")) { diag_.error(at, what + " takes 'L' or 'filename', not both"); return; }
        if (power > 0) diag_.warning(ps.peek("power")->loc, what + ": 'power' is not supported; 'scale' is used as given");
        if (const Param* p = ps.find("illuminance")) diag_.warning(p->loc, what + ": 'illuminance' is not supported; 'scale' is used as given");
        if (const Param* p = ps.find("portal")) diag_.warning(p->loc, what + ": portals are not supported; the map is sampled without one");
        if (file.empty()) {
            const Spectrum L = spectrum_param(ps, "L", Spectrum(1.0f), SpectrumUse::Illuminant) * scale;
            scene_.lights.push_back(make_environment(L, Image(), Transform()));
        } else {
            Diagnostics local;
            auto img = read_image(resolve(file), local);
            const SourceLoc file_loc = ps.peek("filename")->loc;
            if (!img) {
                diag_.error(file_loc, "cannot read environment map '" + resolve(file) + "': " +
                                          (local.entries().empty() ? "unreadable" : local.entries().front().message));
                return;
            }
            if (img->width != img->height) {
                diag_.error(file_loc, "environment map '" + file + "' is " + std::to_string(img->width) + "x" + std::to_string(img->height) +
                                          "; pbrt-v4 needs a square equal-area image");
                return;
            }
            // The light's transform at the directive maps its space, in which the square is laid
            // out, to the world.
            scene_.lights.push_back(make_environment(Spectrum(scale), latlong_from_equal_area(*img, gs_.ctm), Transform()));
        }
    } else if (type == "goniometric" || type == "projection") {
        for (Param& p : ps.params) p.used = true;
        diag_.warning(at, what + " is not supported; it is skipped");
        return;
    } else {
        const std::vector<std::string> known = {"point", "spot", "distant", "infinite", "goniometric", "projection"};
        std::string msg = "unknown light type \"" + type + "\"";
        const std::string near = closest_match(type, known);
        if (!near.empty()) msg += "; did you mean \"" + near + "\"?";
        diag_.error(at, msg);
        return;
    }
    ps.warn_unused(what, diag_);
}

void Importer::area_light_source(const std::string& type, ParamSet& ps, const SourceLoc& at) {
    if (type != "diffuse") {
        diag_.error(at, "unknown area light type \"" + type + "\" (pbrt-v4 has \"diffuse\")");
        return;
    }
    AreaLightDesc a;
    a.present = true;
    a.loc = at;
    a.L = spectrum_param(ps, "L", Spectrum(1.0f), SpectrumUse::Illuminant) * ps.get_float("scale", 1, diag_);
    a.two_sided = ps.get_bool("twosided", false, diag_);
    a.power = ps.get_float("power", -1, diag_);
    if (const Param* p = ps.find("filename")) diag_.warning(p->loc, "image area lights are not supported; 'L' is emitted uniformly");
    ps.warn_unused("area light \"diffuse\"", diag_);
    gs_.area_light = a;
}

}  // namespace neumann::pbrt
