// BSDF configurations shared by the material tests, and adapters from a Bsdf to the chi-square
// helper's sampler and pdf callbacks.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "materials/bsdf.h"
#include "stat/chi2.h"

namespace neumann::test {

/// Outgoing direction with cos(theta) = c; phi = 0.37 keeps the lobe off the grid's symmetry lines.
inline Vec3f wo_from_cos(float c) {
    const float s = safe_sqrt(1 - c * c);
    return normalize(Vec3f(s * std::cos(0.37f), s * std::sin(0.37f), c));
}

inline const std::vector<float>& test_cosines() {
    static const std::vector<float> c = {0.999f, 0.7f, 0.2f, 0.02f};
    return c;
}

struct NamedBsdf {
    std::string name;
    Bsdf bsdf;
};

// Gold at ~550 nm (tabulated optical constants, rounded).
inline const Spectrum gold_eta{0.18f, 0.42f, 1.37f};
inline const Spectrum gold_k{3.42f, 2.35f, 1.77f};

/// Every non-delta configuration the chi-square and consistency tests cover.
inline std::vector<NamedBsdf> glossy_configs() {
    std::vector<NamedBsdf> v;
    v.push_back({"lambert", Lambert{.albedo = Spectrum(0.8f, 0.5f, 0.2f)}});
    for (float n : {1.f, 20.f, 200.f}) {
        v.push_back({"phong n=" + std::to_string(int(n)) + " spec", Phong{.kd = Spectrum(0.f), .ks = Spectrum(0.9f), .exponent = n}});
        v.push_back({"phong n=" + std::to_string(int(n)) + " mix", Phong{.kd = Spectrum(0.4f, 0.3f, 0.2f), .ks = Spectrum(0.5f), .exponent = n}});
    }
    for (float a : {0.05f, 0.3f, 0.8f})
        v.push_back({"rough conductor alpha=" + std::to_string(a), RoughConductor{.alpha = a, .eta = gold_eta, .k = gold_k}});
    for (float a : {0.05f, 0.3f})
        for (float eta : {1.5f, 1 / 1.5f})
            v.push_back({"rough dielectric alpha=" + std::to_string(a) + " eta=" + std::to_string(eta),
                         RoughDielectric{.eta = eta, .alpha = a}});
    for (float a : {0.1f, 0.5f})
        v.push_back({"rough plastic alpha=" + std::to_string(a), Plastic{.albedo = Spectrum(0.7f, 0.5f, 0.3f), .eta = 1.5f, .alpha = a}});
    v.push_back({"smooth plastic", Plastic{.albedo = Spectrum(0.7f, 0.5f, 0.3f), .eta = 1.5f, .alpha = 0}});
    return v;
}

/// Every configuration, including the purely specular ones.
inline std::vector<NamedBsdf> all_configs() {
    std::vector<NamedBsdf> v = glossy_configs();
    v.push_back({"mirror", Mirror{.reflectance = Spectrum(0.9f)}});
    v.push_back({"dielectric eta=1.5", Dielectric{.eta = 1.5f}});
    v.push_back({"dielectric eta=1/1.5", Dielectric{.eta = 1 / 1.5f}});
    v.push_back({"conductor gold", Conductor{.eta = gold_eta, .k = gold_k}});
    v.push_back({"conductor no fresnel", Conductor{.use_fresnel = false, .reflectance = Spectrum(0.7f)}});
    return v;
}

/// Sampler callback for chi2_sphere: delta samples count as "no sample", so their probability
/// shows up as the pdf's missing mass.
inline auto chi2_sampler(const Bsdf& b, Vec3f wo, Transport mode) {
    return [&b, wo, mode](Vec2f u, float u_lobe) -> std::optional<Vec3f> {
        std::optional<BsdfSample> s = bsdf_sample(b, wo, u_lobe, u, mode);
        if (!s || s->is_delta) return std::nullopt;
        return s->wi;
    };
}
inline auto chi2_pdf(const Bsdf& b, Vec3f wo, Transport mode) {
    return [&b, wo, mode](Vec3f wi) { return bsdf_pdf(b, wo, wi, mode); };
}

}  // namespace neumann::test
