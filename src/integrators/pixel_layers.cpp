#include "integrators/pixel_layers.h"

#include "film/film.h"

namespace neumann {

LayerLayout layer_layout(const LayerRequest& request) {
    LayerLayout l;
    auto take = [&](bool wanted, int size) { return wanted ? (l.count += size) - size : -1; };
    l.alpha = take(request.alpha, 1);
    l.albedo = take(request.albedo, 3);
    l.normal = take(request.normal, 3);
    l.depth = take(request.depth, 1);
    l.squares = take(request.variance, 3);
    l.first_hit = request.alpha || request.albedo || request.normal || request.depth;
    return l;
}

void first_hit_values(const Scene& scene, const Ray& ray, const LayerLayout& layout, double* v) {
    SurfaceHit hit;
    const bool found = scene.intersect(ray, hit);
    auto put3 = [&](int at, double a, double b, double c) {
        if (at < 0) return;
        v[at] = a;
        v[at + 1] = b;
        v[at + 2] = c;
    };
    if (layout.alpha >= 0) v[layout.alpha] = found ? 1.0f : 0.0f;
    if (!found) {
        put3(layout.albedo, 0, 0, 0);
        put3(layout.normal, 0, 0, 0);
        if (layout.depth >= 0) v[layout.depth] = 0;
        return;
    }
    if (layout.albedo >= 0) {
        const Spectrum a = bsdf_albedo(scene.bsdf_at(hit));
        put3(layout.albedo, a.r, a.g, a.b);
    }
    put3(layout.normal, hit.ns.x, hit.ns.y, hit.ns.z);
    if (layout.depth >= 0) v[layout.depth] = double(hit.t) * double(length(ray.d));  // t is in units of |d|
}

std::vector<ImageChannel> develop_layers(const Film& film, const LayerLayout& layout, int spp) {
    std::vector<ImageChannel> out;
    const size_t pixels = size_t(film.width()) * size_t(film.height());
    const double n = double(std::max(spp, 1));
    auto mean = [&](const char* name, int at) {
        ImageChannel c{name, std::vector<float>(pixels)};
        for (size_t i = 0; i < pixels; ++i) c.values[i] = float(film.channel_sum(i, at) / n);
        out.push_back(std::move(c));
    };
    if (layout.alpha >= 0) mean("A", layout.alpha);
    if (layout.albedo >= 0) { mean("albedo.R", layout.albedo); mean("albedo.G", layout.albedo + 1); mean("albedo.B", layout.albedo + 2); }
    if (layout.normal >= 0) { mean("normal.X", layout.normal); mean("normal.Y", layout.normal + 1); mean("normal.Z", layout.normal + 2); }
    if (layout.depth >= 0) mean("Z", layout.depth);
    if (layout.squares >= 0) {
        // The variance of the mean of n samples: the unbiased sample variance over n. It treats
        // the samples as independent (Sobol and stratified samples are better than that, so it
        // overestimates theirs) and leaves splats out; 0 with fewer than two samples.
        for (int c = 0; c < 3; ++c) {
            ImageChannel ch{std::string("variance.") + "RGB"[c], std::vector<float>(pixels)};
            for (size_t i = 0; i < pixels && n >= 2; ++i) {
                const double s = film.sample_sum(i, c), sq = film.channel_sum(i, layout.squares + c);
                ch.values[i] = float(std::max(0.0, (sq - s * s / n) / (n - 1)) / n);
            }
            out.push_back(std::move(ch));
        }
    }
    return out;
}

}  // namespace neumann
