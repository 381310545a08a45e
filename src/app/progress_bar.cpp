#include "app/progress_bar.h"

#include <cmath>
#include <string>

namespace neumann {

std::string format_duration(double s) {
    char buf[64];
    if (!(s >= 0) || std::isinf(s)) return "?";
    if (s < 60) std::snprintf(buf, sizeof buf, "%.1f s", s);
    else if (s < 3600) std::snprintf(buf, sizeof buf, "%d min %02d s", int(s / 60), int(s) % 60);
    else std::snprintf(buf, sizeof buf, "%d h %02d min", int(s / 3600), (int(s) % 3600) / 60);
    return buf;
}

void ProgressBar::update(const RenderProgress& p) {
    if (mode_ == Mode::Off) return;
    if (mode_ == Mode::Lines) {
        if (p.elapsed_s - last_line_s_ < line_interval_s_) return;
        last_line_s_ = p.elapsed_s;
        std::fprintf(stderr, "neumann: %5.1f%%  %d spp  %.2f Msamples/s  elapsed %s  ETA %s%s%s\n", p.fraction * 100, p.spp_done,
                     p.samples_per_second * 1e-6, format_duration(p.elapsed_s).c_str(), format_duration(p.eta_s).c_str(),
                     p.status.empty() ? "" : "  ", p.status.c_str());
        std::fflush(stderr);
        return;
    }
    constexpr int width = 30;
    int filled = int(p.fraction * width + 0.5);
    std::string bar(size_t(filled), '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r[%s] %5.1f%%  %d spp  %.2f Msamples/s  elapsed %s  ETA %s%s%s   ", bar.c_str(), p.fraction * 100,
                 p.spp_done, p.samples_per_second * 1e-6, format_duration(p.elapsed_s).c_str(),
                 format_duration(p.eta_s).c_str(), p.status.empty() ? "" : "  ", p.status.c_str());
    std::fflush(stderr);
    drawn_ = true;
}

void ProgressBar::finish() {
    if (mode_ == Mode::Terminal && drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
}

}  // namespace neumann
