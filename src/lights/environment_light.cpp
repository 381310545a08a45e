// Environment light: bilinear equirectangular lookups, the (u, v) -> direction Jacobian
// 2 pi^2 sin(theta), and emission from a disk that covers the scene's bounding sphere.
#include "lights/environment_light.h"
#include "lights/directional_light.h"
#include "math/fast_atan2.h"
#include "math/frame.h"
#include "math/warps.h"

namespace neumann {

Vec2f EnvironmentLight::direction_to_uv(const Vec3f& d) {
    float u = 0.5f + fast_atan2(d.x, -d.z) * inv_two_pi;
    if (!(u < 1)) u = 0;  // atan2 = pi wraps to the left edge
    // atan2 of (sin, cos) keeps theta accurate near the poles, where acos(d.y) is not.
    const float v = fast_atan2(std::sqrt(d.x * d.x + d.z * d.z), d.y) * inv_pi;
    return {clamp(u, 0.0f, one_minus_epsilon), clamp(v, 0.0f, one_minus_epsilon)};
}

Vec3f EnvironmentLight::uv_to_direction(Vec2f uv) {
    const float theta = pi * uv.y, phi = two_pi * (uv.x - 0.5f);
    const float sin_t = std::sin(theta);
    return {sin_t * std::sin(phi), std::cos(theta), -sin_t * std::cos(phi)};
}

Spectrum EnvironmentLight::lookup(const Vec3f& d_local, float* pdf_w) const {
    if (image.empty()) {
        if (pdf_w) *pdf_w = uniform_sphere_pdf();
        return scale;
    }
    const Vec2f uv = direction_to_uv(d_local);
    if (pdf_w) {
        // sin(theta) from the horizontal components stays accurate near the poles.
        const float sin_t = std::sqrt(d_local.x * d_local.x + d_local.z * d_local.z);
        const float pdf = sin_t > 0 ? distribution.pdf(uv) / (2 * pi * pi * sin_t) : 0.0f;
        *pdf_w = std::isfinite(pdf) ? pdf : 0.0f;
    }
    return scale * bilinear(uv);
}

Spectrum EnvironmentLight::lookup_world(const Vec3f& d_world, float* pdf_w) const {
    if (image.empty()) return lookup(d_world, pdf_w);  // reads no direction
    return lookup(normalize(to_world.inverse().vector(d_world)), pdf_w);
}

Spectrum EnvironmentLight::bilinear(Vec2f uv) const {
    const int w = image.width, h = image.height;
    if (!(uv.x >= 0 && uv.x <= 1 && uv.y >= 0 && uv.y <= 1)) return {};  // NaN directions
    // Continuous pixel coordinates with pixel centres on the integers.
    const float x = uv.x * float(w) - 0.5f, y = uv.y * float(h) - 0.5f;
    const float xf = std::floor(x), yf = std::floor(y);
    const float fx = x - xf, fy = y - yf;
    // uv.x in [0, 1] puts xf in [-1, w - 1]: wrapping is a compare (no integer division).
    int x0 = int(xf);
    if (x0 < 0) x0 += w;
    if (x0 >= w) x0 -= w;
    const int x1 = x0 + 1 == w ? 0 : x0 + 1;  // wraps across the seam
    const int y0 = std::clamp(int(yf), 0, h - 1), y1 = std::clamp(int(yf) + 1, 0, h - 1);  // clamps at the poles
    return (1 - fy) * ((1 - fx) * image.at(x0, y0) + fx * image.at(x1, y0)) +
           fy * ((1 - fx) * image.at(x0, y1) + fx * image.at(x1, y1));
}

void EnvironmentLight::prefetch_texels(Vec2f uv) const {
    // The lookup at the end of sample_Li reads the rows around uv once the direction has been
    // built and mapped back: a few hundred cycles in which the image's cache misses can resolve.
    // The texel holding uv and its nearer row neighbour, not bilinear()'s exact footprint: the
    // same cache lines, for less arithmetic (sharing bilinear()'s measured 4 % slower on the dragon).
    const int w = image.width, h = image.height;
    const int x = std::clamp(int(uv.x * float(w)), 0, w - 1), y = std::clamp(int(uv.y * float(h)), 0, h - 1);
    const int y_other = uv.y * float(h) - float(y) < 0.5f ? std::max(y - 1, 0) : std::min(y + 1, h - 1);
    __builtin_prefetch(&image.at(x, y));
    __builtin_prefetch(&image.at(x, y_other));
}

Spectrum EnvironmentLight::Le_infinite(const Vec3f& dir) const { return Le_infinite(dir, nullptr); }

Spectrum EnvironmentLight::Le_infinite(const Vec3f& dir, float* pdf_w) const {
    return lookup_world(dir, pdf_w);
}

float EnvironmentLight::pdf_Li(const Vec3f&, const Vec3f& wi, const Vec3f&, const Vec3f&) const {
    float pdf = 0;
    lookup_world(wi, &pdf);
    return pdf;
}

LightSample EnvironmentLight::sample_Li(const Vec3f& ref_p, Vec2f u) const {
    LightSample s;
    Vec3f wi;
    if (image.empty()) {
        wi = normalize(to_world.vector(square_to_uniform_sphere(u)));
    } else {
        Distribution2DSample ds = distribution.sample(u);
        if (!(ds.pdf > 0)) return s;
        prefetch_texels(ds.point);
        // The pole itself (v = 0, reached by u.y = 0, e.g. the first point of a Sobol sequence) has
        // no finite density over directions; step off it by 2^-24 in v, inside the same pixel row.
        ds.point.y = std::max(ds.point.y, 0x1p-24f);
        wi = normalize(to_world.vector(uv_to_direction(ds.point)));
    }
    // Density and radiance are evaluated for the returned direction itself (through the same
    // world-to-local path as pdf_Li and Le_infinite), so later queries for it agree exactly.
    float pdf = 0;
    s.radiance = lookup_world(wi, &pdf);
    if (!(pdf > 0)) return LightSample{};
    s.pdf_w = pdf;
    s.wi = wi;
    s.distance = infinity;
    s.p_light = ref_p + wi * (4 * scene_radius);
    s.n_light = -wi;
    return s;
}

EmitSample EnvironmentLight::sample_Le(Vec2f u_pos, Vec2f u_dir) const {
    EmitSample e;
    const LightSample dir = sample_Li(scene_center, u_dir);
    if (!(dir.pdf_w > 0)) return e;
    const Frame frame(dir.wi);
    const Vec2f d = square_to_disk_concentric(u_pos);
    const Vec3f origin = scene_center + (dir.wi + frame.s * d.x + frame.t * d.y) * scene_radius;
    e.ray = Ray{origin, -dir.wi};
    e.n_light = -dir.wi;
    e.Le = dir.radiance;
    e.pdf_pos_a = 1 / (pi * sqr(scene_radius));
    e.pdf_dir_w = dir.pdf_w;
    return e;
}

void EnvironmentLight::pdf_Le(const Ray& ray, const Vec3f&, float& pdf_pos_a, float& pdf_dir_w) const {
    pdf_pos_a = 1 / (pi * sqr(scene_radius));
    pdf_dir_w = pdf_Li(ray.o, -normalize(ray.d), {}, {});
}

void EnvironmentLight::preprocess(const Bounds3f& scene_bounds) {
    detail::scene_sphere(scene_bounds, scene_center, scene_radius);
}

namespace {

// Integral over [v0, v1] of the weight that goes linearly from w0 to w1, times sin(pi v).
double linear_times_sin(double v0, double v1, double w0, double w1) {
    const double p = double(pi), b = (w1 - w0) / (v1 - v0), a = w0 - b * v0;
    auto F = [&](double v) { return -(a + b * v) * std::cos(p * v) / p + b * std::sin(p * v) / (p * p); };
    return F(v1) - F(v0);
}

}  // namespace

EnvironmentLight make_environment(const Spectrum& radiance_scale, Image image, const Transform& to_world) {
    EnvironmentLight env;
    env.scale = radiance_scale;
    env.to_world = to_world;
    if (image.empty() || image.width <= 0 || image.height <= 0) {
        env.integral_Le = radiance_scale * four_pi;
        return env;
    }
    const int w = image.width, h = image.height;
    std::vector<float> luminance(size_t(w) * size_t(h));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Spectrum& px = image.at(x, y);
            for (int c = 0; c < 3; ++c)
                if (!(std::isfinite(px[c]) && px[c] > 0)) px[c] = 0;
            luminance[size_t(y) * size_t(w) + size_t(x)] = (radiance_scale * px).luminance();
        }
    auto lum = [&](int x, int y) {
        x = (x + w) % w;  // wrap in u, clamp in v, as the lookup does
        y = std::clamp(y, 0, h - 1);
        return luminance[size_t(y) * size_t(w) + size_t(x)];
    };
    std::vector<float> weights(size_t(w) * size_t(h));
    Spectrum integral;
    for (int y = 0; y < h; ++y) {
        // Row y spans theta in [pi y / h, pi (y + 1) / h]; its mean sin(theta) weights the row.
        const double t0 = pi * double(y) / h, t1 = pi * double(y + 1) / h;
        const float mean_sin = float((std::cos(t0) - std::cos(t1)) / (t1 - t0));
        // The interpolated radiance's mean over a pixel: each axis gives the pixel 3/4 and its two
        // neighbours 1/8 each (their hat functions reach half a pixel into it).
        const float k[3] = {0.125f, 0.75f, 0.125f};
        for (int x = 0; x < w; ++x) {
            float mean = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) mean += k[dy + 1] * k[dx + 1] * lum(x + dx, y + dy);
            weights[size_t(y) * size_t(w) + size_t(x)] = mean * mean_sin;
        }
        // Solid angle the row carries in the interpolation: (2 pi^2 / w) times the integral of its
        // hat function in v times sin(pi v); the hat is flat from the first and last row centres
        // to the poles, where the lookup clamps.
        const double c = (y + 0.5) / h, below = (y - 0.5) / h, above = (y + 1.5) / h;
        const double hat_sin = (y == 0 ? linear_times_sin(0, c, 1, 1) : linear_times_sin(below, c, 0, 1)) +
                               (y == h - 1 ? linear_times_sin(c, 1, 1, 1) : linear_times_sin(c, above, 1, 0));
        Spectrum row_sum;
        for (int x = 0; x < w; ++x) row_sum += image.at(x, y);
        integral += row_sum * float(2 * double(pi) * double(pi) / w * hat_sin);
    }
    env.integral_Le = integral * radiance_scale;
    env.distribution = Distribution2D(weights, w, h);
    env.image = std::move(image);
    return env;
}

}  // namespace neumann
