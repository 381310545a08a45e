// <sensor> (perspective, thinlens) with its <film>, <rfilter> and <sampler>, and <integrator>,
// mapped to neumann's camera and RenderSettings. Mitsuba's camera looks down its local +z with
// +y up and +x to the image's left; its max_depth counts path segments where ours counts
// scattering events (docs/scene_import.md).
#include <cmath>
#include <cstdlib>

#include "scene_file/mitsuba/importer.h"

namespace neumann::mitsuba {

void Importer::integrator(const Element& e) {
    if (integrator_seen_) diag_.warning(e.loc(), "a second <integrator> replaces the first");
    integrator_seen_ = true;
    PropertyList ps(e, sub_);
    const auto type_attr = sub_.attr(e, "type");
    if (!type_attr) return;
    const std::string& type = *type_attr;
    const std::string what = "integrator '" + type + "'";
    settings_.integrator_loc = e.loc();
    settings_.integrator_params.clear();
    if (type == "path" || type == "volpath" || type == "volpathmis") settings_.integrator = "path";
    else if (type == "bdpt") settings_.integrator = "bdpt";
    else if (type == "ptracer") settings_.integrator = "light";
    else if (type == "direct") settings_.integrator = "path";
    else {
        diag_.error(e.loc("type"), "integrator '" + type + "' is not supported (supported: path, volpath, volpathmis, bdpt, ptracer, direct)");
        return;
    }
    if (type == "direct") {
        // Direct illumination: what the camera sees and one scattering event.
        settings_.max_depth = 1;
        ps.find("emitter_samples");
        ps.find("bsdf_samples");
        ps.find("shading_samples");
    } else {
        // Mitsuba counts segments (1 = emitters seen directly, 2 = direct lighting, -1 = no limit);
        // our max_depth counts scattering events, one fewer. "No limit" is 1024 events, which
        // Russian roulette never lets a path reach.
        const int depth = ps.get_int("max_depth", -1);
        if (depth < -1) diag_.error(ps.loc_of("max_depth"), "'max_depth' must be -1 (no limit) or at least 0, got " + std::to_string(depth));
        else if (depth == 0) {
            diag_.warning(ps.loc_of("max_depth"), "'max_depth' 0 renders black in Mitsuba; neumann's smallest depth shows the emitters "
                                                  "the camera sees (Mitsuba's max_depth 1)");
            settings_.max_depth = 0;
        } else settings_.max_depth = depth == -1 ? 1024 : std::min(depth - 1, 1024);
        // Where Russian roulette starts changes noise, not the image.
        ps.find("rr_depth");
    }
    if (const Property* p = ps.peek("hide_emitters"); p && ps.get_bool("hide_emitters", false))
        diag_.warning(p->el.loc(), what + ": 'hide_emitters' is not supported; emitters seen directly are rendered");
    if (type == "ptracer") ps.find("samples_per_pass");
    ps.warn_unused(what);
}

void Importer::sensor(const Element& e) {
    if (camera_.present) diag_.warning(e.loc(), "a second <sensor> replaces the first (neumann renders one view)");
    PropertyList ps(e, sub_);
    const auto type_attr = sub_.attr(e, "type");
    if (!type_attr) return;
    const std::string& type = *type_attr;
    const std::string what = "sensor '" + type + "'";
    if (type != "perspective" && type != "thinlens" && type != "orthographic") {
        diag_.error(e.loc("type"), "sensor '" + type + "' is not supported (supported: perspective, thinlens, orthographic)");
        return;
    }
    camera_ = CameraState{};
    camera_.present = true;
    camera_.loc = e.loc();
    bool ok = true;
    camera_.to_world = ps.get_transform("to_world", ok);
    camera_.orthographic = type == "orthographic";
    if (ps.peek("focal_length") && ps.peek("fov"))
        diag_.error(ps.loc_of("focal_length"), "give 'fov' or 'focal_length', not both");
    if (camera_.orthographic) {
        // Mitsuba's orthographic sensor sees [-1, 1] across the image's width, scaled by to_world.
    } else if (!ps.peek("fov")) {
        // A 35 mm equivalent focal length ("50mm", Mitsuba's default when there is no fov), along
        // the 36 x 24 mm diagonal.
        const std::string f = ps.get_string("focal_length", "50mm");
        char* end = nullptr;
        const double mm = std::strtod(f.c_str(), &end);
        if (!(mm > 0) || (std::string(end) != "mm" && std::string(end) != "")) {
            diag_.error(ps.loc_of("focal_length"), "bad 'focal_length' \"" + f + "\" (expected e.g. \"50mm\")");
        } else {
            camera_.fov = float(2 * std::atan(std::sqrt(36.0 * 36.0 + 24.0 * 24.0) / (2 * mm)) * 180 / pi);
            camera_.fov_axis = "diagonal";
        }
    } else {
        camera_.fov = ps.get_float("fov", camera_.fov);
        if (!(camera_.fov > 0 && camera_.fov < 180)) {
            diag_.error(ps.loc_of("fov"), "'fov' must be in (0, 180) degrees, got " + fmt(camera_.fov));
            camera_.fov = 39.3077f;
        }
        camera_.fov_axis = ps.get_string("fov_axis", "x");
        if (camera_.fov_axis != "x" && camera_.fov_axis != "y" && camera_.fov_axis != "diagonal" && camera_.fov_axis != "smaller" &&
            camera_.fov_axis != "larger") {
            diag_.error(ps.loc_of("fov_axis"), "'fov_axis' must be x, y, diagonal, smaller or larger, got \"" + camera_.fov_axis + "\"");
            camera_.fov_axis = "x";
        }
    }
    if (type == "thinlens") {
        if (!ps.peek("aperture_radius")) diag_.error(e.loc(), "sensor 'thinlens' needs <float name=\"aperture_radius\">");
        camera_.aperture_radius = ps.get_float("aperture_radius", 0);
        // Mitsuba focuses at far_clip (10^4) unless told otherwise.
        camera_.focus_distance = ps.get_float("focus_distance", ps.peek("far_clip") ? ps.get_float("far_clip", 1e4f) : 1e4f);
        ps.find("far_clip");
        if (camera_.aperture_radius < 0) diag_.error(ps.loc_of("aperture_radius"), "'aperture_radius' must not be negative");
        if (!(camera_.focus_distance > 0)) diag_.error(ps.loc_of("focus_distance"), "'focus_distance' must be positive");
    }
    // Neumann does not clip; finish() warns where the scene reaches past the clipping planes.
    camera_.near_clip = ps.get_float("near_clip", camera_.near_clip);
    camera_.far_clip = ps.get_float("far_clip", camera_.far_clip);
    camera_.near_loc = ps.loc_of("near_clip");
    camera_.far_loc = ps.loc_of("far_clip");
    if (type != "thinlens") ps.find("focus_distance");  // read by every Mitsuba camera, used by none without a lens
    for (const char* k : {"principal_point_offset_x", "principal_point_offset_y"})
        if (ps.peek(k) && ps.get_float(k, 0) != 0) diag_.warning(ps.loc_of(k), std::string("'") + k + "' is not supported; the image is centred");
    ps.find("shutter_open");
    ps.find("shutter_close");  // no motion, so the shutter interval does not matter
    ps.find("srf");
    for (PropertyList::Object& o : ps.objects) {
        auto target = deref(o.el, {"film", "sampler"});
        o.used = true;
        if (!target) continue;
        if (target->tag() == "film") film(*target);
        else if (target->tag() == "sampler") sampler(*target);
    }
    ps.warn_unused(what);
}

void Importer::film(const Element& e) {
    PropertyList ps(e, sub_);
    const auto type_attr = sub_.attr(e, "type");
    if (!type_attr) return;
    const std::string& type = *type_attr;
    if (type != "hdrfilm" && type != "specfilm")
        diag_.warning(e.loc("type"), "film '" + type + "' is read as an 'hdrfilm' (linear RGB radiance)");
    const std::string what = "film '" + type + "'";
    camera_.width = ps.get_int("width", 768);
    camera_.height = ps.get_int("height", 576);
    for (const char* key : {"width", "height"}) {
        const int v = std::string(key) == "width" ? camera_.width : camera_.height;
        if (v < 1 || v > 16384) {
            diag_.error(ps.loc_of(key), std::string("'") + key + "' must be in [1, 16384], got " + std::to_string(v));
            camera_.width = camera_.height = 64;
        }
    }
    if (ps.peek("crop_width") || ps.peek("crop_height") || ps.peek("crop_offset_x") || ps.peek("crop_offset_y")) {
        const int cx = ps.get_int("crop_offset_x", 0), cy = ps.get_int("crop_offset_y", 0);
        const int cw = ps.get_int("crop_width", camera_.width - cx), ch = ps.get_int("crop_height", camera_.height - cy);
        if (cx < 0 || cy < 0 || cw < 1 || ch < 1 || cx + cw > camera_.width || cy + ch > camera_.height)
            diag_.error(ps.loc_of("crop_width"), "the crop window must lie inside the image");
        else
            settings_.crop = {float(cx) / float(camera_.width), float(cx + cw) / float(camera_.width), float(cy) / float(camera_.height),
                              float(cy + ch) / float(camera_.height)};
    }
    // How the image is stored (channels, precision, format) leaves the pixels' values alone; the
    // file written is the command line's -o (or SCENE.png).
    for (const char* k : {"file_format", "pixel_format", "component_format", "sample_border", "compensate", "banner"}) ps.find(k);
    for (PropertyList::Object& o : ps.objects) {
        auto target = deref(o.el, {"rfilter"});
        o.used = true;
        if (target) rfilter(*target);
    }
    ps.warn_unused(what);
}

void Importer::rfilter(const Element& e) {
    PropertyList ps(e, sub_);
    const auto type_attr = sub_.attr(e, "type");
    if (!type_attr) return;
    const std::string& type = *type_attr;
    if (type == "box") {
        settings_.filter = FilterKind::Box;
    } else if (type == "gaussian") {
        // Mitsuba's default (stddev 0.5, cut at 4 stddev) and ours (sigma 0.5, cut at 1.5 px)
        // differ only in the far tails.
        settings_.filter = FilterKind::Gaussian;
        const float sd = ps.get_float("stddev", 0.5f);
        if (sd != 0.5f) diag_.warning(ps.loc_of("stddev"), "Gaussian 'stddev' other than 0.5 is not supported; using 0.5");
    } else if (type == "tent" || type == "mitchell" || type == "catmullrom" || type == "lanczos") {
        settings_.filter = FilterKind::Gaussian;
        for (const char* k : {"radius", "B", "C", "lobes"}) ps.find(k);
        diag_.warning(e.loc("type"), "rfilter '" + type + "' is not supported; using the Gaussian filter (sigma 0.5)");
    } else {
        diag_.error(e.loc("type"), "unknown rfilter '" + type + "' (expected box, gaussian, tent, mitchell, catmullrom or lanczos)");
        return;
    }
    ps.warn_unused("rfilter '" + type + "'");
}

void Importer::sampler(const Element& e) {
    PropertyList ps(e, sub_);
    const auto type_attr = sub_.attr(e, "type");
    if (!type_attr) return;
    const std::string& type = *type_attr;
    // Every sampler converges to the same image; ours are independent, stratified and Sobol.
    if (type == "independent") settings_.sampler = SamplerKind::Independent;
    else if (type == "stratified" || type == "multijitter") settings_.sampler = SamplerKind::Stratified;
    else if (type == "ldsampler" || type == "orthogonal") settings_.sampler = SamplerKind::Sobol;
    else {
        diag_.error(e.loc("type"), "unknown sampler '" + type + "' (expected independent, stratified, multijitter, orthogonal or ldsampler)");
        return;
    }
    const int spp = ps.get_int("sample_count", 4);
    if (spp < 1 || spp > (1 << 24)) diag_.error(ps.loc_of("sample_count"), "'sample_count' must be in [1, 16777216], got " + std::to_string(spp));
    else settings_.spp = spp;
    if (ps.peek("seed")) {
        const int seed = ps.get_int("seed", 0);
        if (seed < 0) diag_.error(ps.loc_of("seed"), "'seed' must not be negative");
        else settings_.seed = uint64_t(seed);
    }
    for (const char* k : {"jitter", "strength"}) ps.find(k);
    ps.warn_unused("sampler '" + type + "'");
}

void Importer::make_camera() {
    CameraDesc d;
    d.width = camera_.width;
    d.height = camera_.height;
    const Transform& c = camera_.to_world;
    d.position = c.point({0, 0, 0});
    const Vec3f forward = normalize(c.vector({0, 0, 1})), up = normalize(c.vector({0, 1, 0}));
    const Vec3f image_right = -c.vector({1, 0, 0});  // Mitsuba's camera x points left
    d.look_at = d.position + forward;
    d.up = up;
    d.mirrored = dot(image_right, cross(forward, up)) < 0;
    // Our fov spans the shorter side; Mitsuba's spans fov_axis.
    const float t = std::tan(radians(camera_.fov) * 0.5f);
    const float w = float(d.width), h = float(d.height);
    float half_x = t, half_y = t;
    const std::string& axis = camera_.fov_axis;
    if (axis == "x" || (axis == "smaller" && w <= h) || (axis == "larger" && w >= h)) half_y = t * h / w;
    else if (axis == "y" || axis == "smaller" || axis == "larger") half_x = t * w / h;
    else {
        const float diag = std::sqrt(w * w + h * h);
        half_x = t * w / diag;
        half_y = t * h / diag;
    }
    d.fov_deg = 2 * std::atan(std::min(half_x, half_y)) * 180.0f / pi;
    if (camera_.orthographic) {
        d.projection = Projection::Orthographic;
        d.ortho_extent = 2 * length(c.vector({1, 0, 0})) * std::min(w, h) / w;
    }
    if (camera_.aperture_radius > 0) {
        d.aperture_radius = camera_.aperture_radius;
        d.focus_distance = camera_.focus_distance;
    }
    scene_.camera = Camera(d);
}

}  // namespace neumann::mitsuba
