// Coated diffuse BSDF. The coating albedo E(mu) of a rough coating is integrated once per (alpha,
// eta) over the visible-normal sampling square and kept in a small table; E_avg = 2 int E mu dmu is
// computed from the same table, so the diffuse base is normalised exactly against what it uses.
#include "materials/plastic.h"

#include <memory>
#include <mutex>
#include <vector>

#include "materials/bsdf_local.h"
#include "materials/microfacet.h"
#include "math/warps.h"

namespace neumann {

namespace {

constexpr int table_size = 64;
// Table entries sit slightly above the integral: quadrature and interpolation errors must not
// let E underestimate the coating's albedo (that would let the total exceed 1).
constexpr float table_margin = 1e-3f;

struct CoatingTable {
    float alpha, eta;
    float e[table_size];  // E at mu = k / (table_size - 1); unused for a smooth coating
    float e_avg;          // 2 int_0^1 E(mu) mu dmu
};

// 8-point Gauss-Legendre on [0, 1] (standard nodes and weights mapped from [-1, 1]).
constexpr double gl_x[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                            0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
constexpr double gl_w[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                            0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

// Albedo of the rough coating lobe: the mean sample weight F G2 / G1 over the VNDF square.
double rough_coating_albedo(const Ggx& ggx, float eta, float mu) {
    const Vec3f wo(safe_sqrt(1 - mu * mu), 0, mu);
    constexpr int panels = 8;
    double sum = 0;
    for (int a = 0; a < panels; ++a)
        for (int b = 0; b < panels; ++b)
            for (int i = 0; i < 8; ++i)
                for (int j = 0; j < 8; ++j) {
                    const Vec2f u(float((a + 0.5 * (gl_x[i] + 1)) / panels), float((b + 0.5 * (gl_x[j] + 1)) / panels));
                    const Vec3f wm = ggx.sample_visible(wo, u);
                    const Vec3f wi = reflect(wo, wm);
                    if (wi.z <= 0) continue;
                    const double w = fresnel_dielectric(dot(wo, wm), eta) * ggx.G2(wo, wi) / ggx.G1(wo);
                    sum += 0.25 * gl_w[i] * gl_w[j] * w;
                }
    return sum / (panels * panels);
}

std::unique_ptr<CoatingTable> build_table(float alpha, float eta) {
    auto t = std::make_unique<CoatingTable>();
    t->alpha = alpha;
    t->eta = eta;
    if (alpha <= 0) {
        // Smooth: E = F exactly; E_avg by composite Gauss-Legendre (64 panels).
        double s = 0;
        for (int p = 0; p < 64; ++p)
            for (int i = 0; i < 8; ++i) {
                const double mu = (p + 0.5 * (gl_x[i] + 1)) / 64;
                s += 0.5 / 64 * gl_w[i] * 2 * mu * fresnel_dielectric(float(mu), eta);
            }
        t->e_avg = float(s);
        return t;
    }
    const Ggx ggx{std::max(alpha, min_microfacet_alpha)};
    for (int k = 0; k < table_size; ++k) {
        const float mu = std::max(1e-3f, float(k) / (table_size - 1));
        t->e[k] = std::min(1.0f, float(rough_coating_albedo(ggx, eta, mu)) + table_margin);
    }
    // 2 int E mu dmu of the piecewise-linear interpolant, exactly (Simpson is exact for quadratics).
    double s = 0;
    const double h = 1.0 / (table_size - 1);
    for (int k = 0; k + 1 < table_size; ++k) {
        const double m0 = k * h, m1 = m0 + h, mm = m0 + h / 2;
        const double e0 = t->e[k], e1 = t->e[k + 1], em = 0.5 * (e0 + e1);
        s += h / 6 * (e0 * m0 + 4 * em * mm + e1 * m1);
    }
    t->e_avg = float(2 * s);
    return t;
}

// Tables live for the whole run (one per distinct coating); each thread remembers its last one.
const CoatingTable& coating_table(float alpha, float eta) {
    thread_local const CoatingTable* last = nullptr;
    if (last && last->alpha == alpha && last->eta == eta) return *last;
    static std::mutex mutex;
    static std::vector<std::unique_ptr<CoatingTable>> tables;
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& t : tables)
        if (t->alpha == alpha && t->eta == eta) return *(last = t.get());
    tables.push_back(build_table(alpha, eta));
    return *(last = tables.back().get());
}

float table_lookup(const CoatingTable& t, float mu) {
    const float x = clamp(mu, 0.0f, 1.0f) * (table_size - 1);
    const int k = std::min(int(x), table_size - 2);
    const float f = x - float(k);
    return (1 - f) * t.e[k] + f * t.e[k + 1];
}

}  // namespace

float Plastic::coating_albedo(float cos_o) const {
    if (alpha <= 0) return fresnel_dielectric(std::abs(cos_o), eta);
    return table_lookup(coating_table(alpha, eta), std::abs(cos_o));
}

float Plastic::specular_prob(float cos_o) const {
    const float e = coating_albedo(cos_o);
    const float d = std::max(0.0f, albedo.average()) * (1 - e);
    return e + d > 0 ? e / (e + d) : 1;
}

Spectrum Plastic::eval(const Vec3f& wo_in, const Vec3f& wi_in, Transport) const {
    if (!same_hemisphere(wo_in, wi_in)) return {};
    const Vec3f wo = wo_in.z < 0 ? detail::flip_z(wo_in) : wo_in;
    const Vec3f wi = wo_in.z < 0 ? detail::flip_z(wi_in) : wi_in;
    const CoatingTable& t = coating_table(alpha, eta);
    const float e_o = alpha <= 0 ? fresnel_dielectric(wo.z, eta) : table_lookup(t, wo.z);
    const float e_i = alpha <= 0 ? fresnel_dielectric(wi.z, eta) : table_lookup(t, wi.z);
    Spectrum v = albedo * ((1 - e_o) * (1 - e_i) / (pi * (1 - t.e_avg)) * wi.z);
    if (alpha > 0) {
        const Ggx ggx{std::max(alpha, min_microfacet_alpha)};
        const Vec3f wm = normalize(wo + wi);
        v += Spectrum(ggx.D(wm) * ggx.G2(wo, wi) * fresnel_dielectric(detail::half_vector_cos(wo, wi), eta) / (4 * wo.z));
    }
    return v.is_valid() ? v : Spectrum();
}

float Plastic::pdf(const Vec3f& wo_in, const Vec3f& wi_in, Transport) const {
    if (!same_hemisphere(wo_in, wi_in)) return 0;
    const Vec3f wo = wo_in.z < 0 ? detail::flip_z(wo_in) : wo_in;
    const Vec3f wi = wo_in.z < 0 ? detail::flip_z(wi_in) : wi_in;
    const float ps = specular_prob(wo.z);
    float p = (1 - ps) * wi.z * inv_pi;
    if (alpha > 0) {
        const Ggx ggx{std::max(alpha, min_microfacet_alpha)};
        const Vec3f wm = normalize(wo + wi);
        const float wo_m = dot(wo, wm);
        if (wo_m > 0) p += ps * ggx.pdf_visible(wo, wm) / (4 * wo_m);
    }
    return std::isfinite(p) ? p : 0;
}

std::optional<BsdfSample> Plastic::sample(const Vec3f& wo_in, float u_lobe, Vec2f u, Transport mode) const {
    if (wo_in.z == 0) return std::nullopt;
    const bool flipped = wo_in.z < 0;
    const Vec3f wo = flipped ? detail::flip_z(wo_in) : wo_in;
    const float ps = specular_prob(wo.z);
    Vec3f wi;
    if (u_lobe < ps) {
        if (alpha <= 0) {
            BsdfSample s;
            s.wi = detail::reflect_z(wo_in);
            s.pdf = ps;
            s.weight = Spectrum(fresnel_dielectric(wo.z, eta) / ps);
            s.is_delta = true;
            if (!detail::valid_weight(s.weight)) return std::nullopt;
            return s;
        }
        const Ggx ggx{std::max(alpha, min_microfacet_alpha)};
        wi = reflect(wo, ggx.sample_visible(wo, u));
    } else {
        wi = square_to_cosine_hemisphere(u);
    }
    if (wi.z <= 0) return std::nullopt;
    BsdfSample s;
    s.wi = flipped ? detail::flip_z(wi) : wi;
    s.pdf = pdf(wo_in, s.wi, mode);
    if (!(s.pdf > 0) || !std::isfinite(s.pdf)) return std::nullopt;
    s.weight = eval(wo_in, s.wi, mode) / s.pdf;
    if (!detail::valid_weight(s.weight)) return std::nullopt;
    return s;
}

}  // namespace neumann
