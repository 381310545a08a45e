#include "integrators/cost_view.h"

#include <algorithm>

#include "film/filter.h"
#include "film/heat_map.h"
#include "integrators/direct_light.h"

namespace neumann {

namespace {
const char* const k_counters[] = {"nodes", "boxes", "triangles", "cells"};

uint64_t counter_value(const TraversalCounts& c, int which) {
    switch (which) {
        case 0: return c.nodes;
        case 1: return c.boxes;
        case 2: return c.triangles;
        default: return c.cells;
    }
}
}  // namespace

ParamSpec CostIntegrator::params() {
    return {string_param("counter", "triangles", "the counter the heat map shows (every counter is an EXR layer)",
                         {"nodes", "boxes", "triangles", "cells"}),
            bool_param("path", false, "count whole path-tracer walks (closest hits and shadow rays, up to max_depth) instead of the camera ray"),
            float_param("scale_max", 0, 0, infinity, "the count at the top of the colour scale (0 = the image's largest pixel mean)"),
            bool_param("color_bar", true, "draw the colour bar with its scale under the heat map")};
}

CostIntegrator::CostIntegrator(const ParamSet& p)
    : counter_(0), path_(p.get_bool("path")), scale_max_(p.get_float("scale_max")), color_bar_(p.get_bool("color_bar")) {
    const std::string c = p.get_string("counter");
    for (int i = 0; i < 4; ++i)
        if (c == k_counters[i]) counter_ = i;
}

std::vector<std::string> CostIntegrator::sample_layer_names() const {
    return {"cost.nodes", "cost.boxes", "cost.triangles", "cost.cells"};
}

Ray CostIntegrator::camera_ray(const Scene& scene, const PixelFilter& filter, int x, int y, Sampler& sampler) {
    // As CameraPathIntegrator::sample_pixel.
    const Vec2f offset = filter.sample_offset(sampler.get_pixel_2d());
    const Vec2f lens = sampler.get_2d();
    return scene.camera.generate_ray({float(x) + 0.5f + offset.x, float(y) + 0.5f + offset.y}, lens);
}

TraversalCounts CostIntegrator::sample_counts(const Scene& scene, const Ray& camera_ray, Sampler& sampler, bool path,
                                              int max_depth, uint64_t& rays) {
    TraversalCounts c;
    const Accel& accel = *scene.accel();
    Hit h;
    if (!path) {
        accel.intersect_counted(camera_ray, h, c);
        return c;
    }
    Ray ray = camera_ray;
    for (int depth = 0;; ++depth) {
        accel.intersect_counted(ray, h, c);
        SurfaceHit hit;
        if (!scene.intersect(ray, hit) || depth >= max_depth) break;
        SurfaceBsdf bsdf(scene, hit);
        const Vec3f wo = -ray.d;
        // The path tracer's next-event estimation: a shadow ray wherever it would trace one.
        const float u_light = sampler.get_1d();
        const Vec2f u_pos = sampler.get_2d();
        if (!bsdf.is_delta() && scene.light_sampler.size() > 0) {
            int light;
            float pick;
            const LightSample ls = sample_light(scene, hit.p, u_light, u_pos, light, pick);
            if (usable(ls) && !bsdf.eval(wo, ls.wi, Transport::Radiance).is_black()) {
                const Ray shadow = std::isinf(ls.distance) ? spawn_ray(hit, ls.wi) : spawn_ray_to(hit, ls.p_light);
                ++rays;
                accel.occluded_counted(shadow, c);
            }
        }
        const float u_lobe = sampler.get_1d();
        const Vec2f u_dir = sampler.get_2d();
        const auto bs = bsdf.sample(wo, u_lobe, u_dir, Transport::Radiance);
        if (!bs || bs->weight.is_black()) break;
        sampler.get_1d();  // the path tracer's Russian roulette dimension, so the walks are its walks
        ray = spawn_ray(hit, bs->wi);
        ++rays;
    }
    return c;
}

Spectrum CostIntegrator::sample_pixel(int x, int y, int, Sampler& sampler, PixelContext& ctx) const {
    const Ray ray = camera_ray(ctx.scene, ctx.filter, x, y, sampler);
    ++ctx.counters.rays;
    const TraversalCounts c = sample_counts(ctx.scene, ray, sampler, path_, ctx.options.max_depth, ctx.counters.rays);
    if (ctx.sample_layers) {
        ctx.sample_layers[0] = double(c.nodes);
        ctx.sample_layers[1] = double(c.boxes);
        ctx.sample_layers[2] = double(c.triangles);
        ctx.sample_layers[3] = double(c.cells);
    }
    return Spectrum(float(counter_value(c, counter_)));
}

void CostIntegrator::begin_pass(const Scene& scene, const RenderOptions&, const PassInfo&) const {
    accel_name_ = scene.accel() ? scene.accel()->name() : "";
}

void CostIntegrator::complete_image(Image& image) const {
    HeatMapOptions o;
    o.scale_max = scale_max_;
    o.color_bar = color_bar_;
    o.label = std::string(k_counters[counter_]) + (path_ ? "/path " : "/ray ") + accel_name_;
    apply_heat_map(image, o);
}

RenderResult CostIntegrator::render(const Scene& scene, const RenderOptions& options) const {
    if (!scene.accel() || !scene.accel()->can_count()) {
        RenderResult r;
        r.error = std::string("the cost view needs a structure that counts its traversal, and ") +
                  (scene.accel() ? scene.accel()->name() : "this one") +
                  " does not (use --accel bvh, bvh-sbvh, kdtree or bruteforce)";
        const CropWindow w = render_window(options.crop, scene.camera.width(), scene.camera.height());
        r.image = Image(w.width(), w.height());
        return r;
    }
    accel_name_ = scene.accel()->name();
    RenderResult r = PixelIntegrator::render(scene, options);
    // Each counter's mean over the image (per camera sample) and largest pixel mean, for --stats.
    for (const ImageChannel& c : r.layers) {
        if (c.name.rfind("cost.", 0) != 0 || c.values.empty()) continue;
        double sum = 0, top = 0;
        for (float v : c.values) { sum += double(v); top = std::max(top, double(v)); }
        r.extra_stats.emplace_back("mean_" + c.name.substr(5), sum / double(c.values.size()));
        r.extra_stats.emplace_back("max_" + c.name.substr(5), top);
    }
    return r;
}

}  // namespace neumann
