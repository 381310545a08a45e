// pbrt-v4 describes colours as spectra; neumann renders RGB. These are the conversions the importer
// uses: named metals and glasses, blackbody emitters, sampled spectra and .spd files.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "math/spectrum.h"
#include "math/vec.h"

namespace neumann::pbrt {

/// A spectrum as wavelength (nm) - value pairs, sorted by wavelength.
struct SampledSpectrum {
    std::vector<float> lambda, value;
    float at(float wavelength) const;  // linear interpolation, clamped at the ends
};

/// The refractive index (eta) or absorption (k) of pbrt's named metals ("metal-Au-eta", "metal-Cu-k"),
/// at the wavelengths that stand for red, green and blue; nothing for other names.
std::optional<Spectrum> named_metal_spectrum(const std::string& name);
/// The index of refraction of pbrt's named glasses ("glass-BK7") at the sodium d line (587.6 nm).
std::optional<float> named_glass_ior(const std::string& name);
/// The names above, for "did you mean".
std::vector<std::string> named_spectrum_names();

/// Linear sRGB of a blackbody at kelvin, scaled to luminance 1 (how pbrt-v4 normalises emitters).
Spectrum blackbody_rgb(float kelvin);
/// Linear sRGB of an emission spectrum, scaled to luminance 1.
Spectrum illuminant_rgb(const SampledSpectrum& s);
/// Linear sRGB of a reflectance spectrum under a daylight (6504 K blackbody) white.
Spectrum reflectance_rgb(const SampledSpectrum& s);
/// The spectrum at the red, green and blue wavelengths (for eta and k, which are not colours).
Spectrum sampled_at_rgb_wavelengths(const SampledSpectrum& s);
/// The wavelengths used for that, in nm.
inline constexpr float rgb_wavelengths_nm[3] = {650.0f, 550.0f, 450.0f};

/// Reads a .spd file: whitespace-separated wavelength-value pairs, '#' comments. False with error set.
bool read_spd_file(const std::string& path, SampledSpectrum& out, std::string& error);

}  // namespace neumann::pbrt
