// The report of `neumann compare`: one self-contained HTML file (no external assets). Images are
// embedded as base64 PNG data URIs, tone-mapped like the PNG writer (the scene's exposure and tone
// curve) at a few exposures each; a split-screen viewer compares any two, an exposure slider swaps
// in the pre-exposed PNGs, false-colour images show each image's error against the reference, a
// table gives relMSE, MAPE and FLIP, and an inline SVG plots relMSE against time, log-log.
#pragma once
#include <string>
#include <vector>
#include "app/error_log.h"
#include "core/image.h"
#include "film/tonemap.h"

namespace neumann {

struct ReportEntry {
    std::string name;              // integrator, or the name given with --images
    std::string source;            // how it was made: "rendered for 10 s" or the file it came from
    Image image;                   // linear radiance
    std::vector<ErrorRow> curve;   // relMSE over time (empty for given images)
    int spp = 0;                   // 0 when unknown (given images)
    double seconds = 0;
    double rel_mse = 0, mape = 0, flip = 0;
    std::string warning;           // shown beside it (e.g. only the last point is exact)
};

struct Report {
    std::string scene;
    double time_s = 0;             // the budget of each render (0: images given)
    std::string reference_source;  // how the reference was made, or its file
    Image reference;
    float exposure = 0;            // stops, the scene's
    ToneCurve tonemap = ToneCurve::Filmic;
    std::vector<ReportEntry> entries;
};

/// The exposure offsets (stops, added to the scene's) embedded for every image.
inline constexpr int report_stops[] = {-3, -2, -1, 0, 1, 2, 3};

/// The whole page.
std::string html_report(const Report& report);

/// Standard base64 (RFC 4648) with padding.
std::string base64(const std::string& bytes);

/// A false-colour map of values in [0, 1] (0 black, through purple and orange, 1 pale yellow).
Image false_colour(const std::vector<float>& t, int width, int height);

}  // namespace neumann
