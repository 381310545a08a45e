// Spectra to RGB for the pbrt-v4 importer. Colour matching uses the multi-lobe Gaussian fit of the
// CIE 1931 observer by Wyman, Sloan and Shirley ("Simple Analytic Approximations to the CIE XYZ
// Color Matching Functions", JCGT 2(2), 2013) and the XYZ -> linear sRGB matrix of IEC 61966-2-1.
#include "scene_file/pbrt/spectra.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace neumann::pbrt {

namespace {

struct NamedMetal {
    const char* name;
    float eta[3], k[3];  // at 650, 550, 450 nm
};

// n and k of each metal at 650, 550 and 450 nm, read (rounded) from published measurements as
// tabulated on refractiveindex.info: Cu, Ag, Au from P. B. Johnson and R. W. Christy, "Optical
// constants of the noble metals", Phys. Rev. B 6, 4370 (1972); Al from A. D. Rakic, "Algorithm for
// the determination of intrinsic optical constants of metal films", Appl. Opt. 34, 4755 (1995);
// CuZn (brass) from M. R. Querry, "Optical constants", US Army CRDC report (1985); MgO and TiO2
// (rutile, ordinary ray) from R. E. Stephens and I. H. Malitson, J. Res. NBS 49, 249 (1952) and
// J. R. DeVore, J. Opt. Soc. Am. 41, 416 (1951), whose k is zero in the visible.
constexpr NamedMetal named_metals[] = {
    {"Ag", {0.14f, 0.12f, 0.13f}, {4.20f, 3.35f, 2.59f}},
    {"Al", {1.49f, 0.96f, 0.62f}, {7.82f, 6.69f, 5.47f}},
    {"Au", {0.17f, 0.43f, 1.45f}, {3.15f, 2.46f, 1.95f}},
    {"Cu", {0.22f, 1.02f, 1.20f}, {3.60f, 2.58f, 2.30f}},
    {"CuZn", {0.44f, 0.53f, 1.09f}, {3.70f, 2.77f, 1.83f}},
    {"MgO", {1.73f, 1.74f, 1.75f}, {0.0f, 0.0f, 0.0f}},
    {"TiO2", {2.56f, 2.65f, 2.83f}, {0.0f, 0.0f, 0.0f}},
};

struct NamedGlass {
    const char* name;
    float nd;
};

// Refractive index at 587.6 nm from the Schott and Ohara catalogues.
constexpr NamedGlass named_glasses[] = {
    {"glass-BK7", 1.5168f}, {"glass-BAF10", 1.6700f}, {"glass-FK51A", 1.4866f}, {"glass-LASF9", 1.8503f},
};

float lobe(float x, float mu, float sigma_below, float sigma_above) {
    const float t = (x - mu) / (x < mu ? sigma_below : sigma_above);
    return std::exp(-0.5f * t * t);
}

Vec3f cie_xyz(float nm) {
    return {1.056f * lobe(nm, 599.8f, 37.9f, 31.0f) + 0.362f * lobe(nm, 442.0f, 16.0f, 26.7f) -
                0.065f * lobe(nm, 501.1f, 20.4f, 26.2f),
            0.821f * lobe(nm, 568.8f, 46.9f, 40.5f) + 0.286f * lobe(nm, 530.9f, 16.3f, 31.1f),
            1.217f * lobe(nm, 437.0f, 11.8f, 36.0f) + 0.681f * lobe(nm, 459.0f, 26.0f, 13.8f)};
}

Spectrum xyz_to_linear_srgb(const Vec3f& c) {
    return {3.2404542f * c.x - 1.5371385f * c.y - 0.4985314f * c.z, -0.9692660f * c.x + 1.8760108f * c.y + 0.0415560f * c.z,
            0.0556434f * c.x - 0.2040259f * c.y + 1.0572252f * c.z};
}

/// Planck's law up to a constant factor (only ratios are used).
double planck(double nm, double kelvin) {
    const double lambda = nm * 1e-9;
    const double c2 = 1.4387769e-2;  // h c / k_B in m K
    return 1.0 / (std::pow(lambda * 1e6, 5.0) * (std::exp(c2 / (lambda * kelvin)) - 1.0));
}

template <class F>
Vec3f integrate_xyz(F&& spectrum) {
    double x = 0, y = 0, z = 0;
    for (int nm = 360; nm <= 830; ++nm) {
        const Vec3f c = cie_xyz(float(nm));
        const double s = spectrum(double(nm));
        x += s * c.x;
        y += s * c.y;
        z += s * c.z;
    }
    return {float(x), float(y), float(z)};
}

Spectrum luminance_one(const Vec3f& xyz) {
    if (!(xyz.y > 0)) return Spectrum(0.0f);
    const Spectrum rgb = xyz_to_linear_srgb(xyz / xyz.y);
    return {std::max(rgb.r, 0.0f), std::max(rgb.g, 0.0f), std::max(rgb.b, 0.0f)};
}

}  // namespace

float SampledSpectrum::at(float wavelength) const {
    if (lambda.empty()) return 0;
    if (wavelength <= lambda.front()) return value.front();
    if (wavelength >= lambda.back()) return value.back();
    const size_t i = size_t(std::upper_bound(lambda.begin(), lambda.end(), wavelength) - lambda.begin());
    const float t = (wavelength - lambda[i - 1]) / (lambda[i] - lambda[i - 1]);
    return value[i - 1] + t * (value[i] - value[i - 1]);
}

std::optional<Spectrum> named_metal_spectrum(const std::string& name) {
    for (const NamedMetal& m : named_metals) {
        const std::string base = std::string("metal-") + m.name;
        if (name == base + "-eta") return Spectrum(m.eta[0], m.eta[1], m.eta[2]);
        if (name == base + "-k") return Spectrum(m.k[0], m.k[1], m.k[2]);
    }
    return std::nullopt;
}

std::optional<float> named_glass_ior(const std::string& name) {
    for (const NamedGlass& g : named_glasses)
        if (name == g.name) return g.nd;
    return std::nullopt;
}

std::vector<std::string> named_spectrum_names() {
    std::vector<std::string> names = {"stdillum-D65", "stdillum-A", "stdillum-D50"};
    for (const NamedMetal& m : named_metals) {
        names.push_back(std::string("metal-") + m.name + "-eta");
        names.push_back(std::string("metal-") + m.name + "-k");
    }
    for (const NamedGlass& g : named_glasses) names.push_back(g.name);
    return names;
}

Spectrum blackbody_rgb(float kelvin) {
    return luminance_one(integrate_xyz([&](double nm) { return planck(nm, kelvin); }));
}

Spectrum illuminant_rgb(const SampledSpectrum& s) {
    return luminance_one(integrate_xyz([&](double nm) { return double(s.at(float(nm))); }));
}

Spectrum reflectance_rgb(const SampledSpectrum& s) {
    // Relative to the white the same illuminant gives, so that a flat spectrum of 1 is (1, 1, 1).
    const Spectrum white = xyz_to_linear_srgb(integrate_xyz([](double nm) { return planck(nm, 6504); }));
    const Spectrum c = xyz_to_linear_srgb(integrate_xyz([&](double nm) { return planck(nm, 6504) * s.at(float(nm)); }));
    return {std::max(c.r / white.r, 0.0f), std::max(c.g / white.g, 0.0f), std::max(c.b / white.b, 0.0f)};
}

Spectrum sampled_at_rgb_wavelengths(const SampledSpectrum& s) {
    return {s.at(rgb_wavelengths_nm[0]), s.at(rgb_wavelengths_nm[1]), s.at(rgb_wavelengths_nm[2])};
}

bool read_spd_file(const std::string& path, SampledSpectrum& out, std::string& error) {
    std::ifstream in(path);
    if (!in) { error = "cannot open '" + path + "'"; return false; }
    std::string line, text;
    while (std::getline(in, line)) {
        const size_t hash = line.find('#');
        text += (hash == std::string::npos ? line : line.substr(0, hash)) + "\n";
    }
    std::istringstream values(text);
    std::vector<std::pair<float, float>> pairs;
    float l = 0, v = 0;
    while (values >> l) {
        if (!(values >> v)) { error = "'" + path + "' has an odd count of numbers (it needs wavelength-value pairs)"; return false; }
        pairs.emplace_back(l, v);
    }
    if (!values.eof()) { error = "'" + path + "' holds something that is not a number"; return false; }
    if (pairs.empty()) { error = "'" + path + "' holds no wavelength-value pairs"; return false; }
    std::sort(pairs.begin(), pairs.end());
    out = {};
    for (auto [a, b] : pairs) { out.lambda.push_back(a); out.value.push_back(b); }
    return true;
}

}  // namespace neumann::pbrt
