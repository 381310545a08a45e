#include "app/error_log.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "app/atomic_file.h"
#include "core/read_file.h"
#include "film/image_metrics.h"
#include "film/io/image_io.h"

namespace neumann {

namespace {

std::string format_row(const ErrorRow& r) {
    return fmt::format("{},{},{:.6f},{:.9g},{:.9g}\n", r.pass, r.spp, r.seconds, r.rel_mse, r.mape);
}

}  // namespace

std::optional<std::vector<ErrorRow>> read_error_log(const std::string& path, std::string& error) {
    std::optional<std::string> text = read_whole_file(path, error);
    if (!text) return std::nullopt;
    std::istringstream in(*text);
    std::string line;
    if (!std::getline(in, line) || line != error_log_header) {
        error = "'" + path + "' is not an error log (no '" + error_log_header + "' header)";
        return std::nullopt;
    }
    std::vector<ErrorRow> rows;
    for (int n = 2; std::getline(in, line); ++n) {
        if (line.empty()) continue;
        ErrorRow r;
        char extra = 0;
        if (std::sscanf(line.c_str(), "%d,%d,%lf,%lf,%lf%c", &r.pass, &r.spp, &r.seconds, &r.rel_mse, &r.mape, &extra) != 5) {
            error = fmt::format("{}:{}: malformed error log row '{}'", path, n, line);
            return std::nullopt;
        }
        rows.push_back(r);
    }
    return rows;
}

bool ErrorLog::open(const std::string& reference_path, const std::string& log_path, int width, int height, std::string& error) {
    Diagnostics diag;
    std::optional<Image> ref = read_image(reference_path, diag);
    if (!ref) {
        error = "cannot read the reference '" + reference_path + "': " + diag.to_string();
        while (!error.empty() && error.back() == '\n') error.pop_back();
        return false;
    }
    if (ref->width != width || ref->height != height) {
        error = fmt::format("the reference '{}' is {}x{}, but the render is {}x{}", reference_path, ref->width, ref->height,
                            width, height);
        return false;
    }
    reference_ = std::move(*ref);
    path_ = log_path;
    out_.open(log_path, std::ios::binary | std::ios::trunc);
    if (!out_) {
        error = "cannot write the error log '" + log_path + "': " + std::strerror(errno);
        return false;
    }
    out_ << error_log_header << '\n' << std::flush;
    return true;
}

void ErrorLog::record(const RenderProgress& progress, const Image& image) {
    ErrorRow r;
    r.pass = int(rows_.size()) + 1;
    r.spp = progress.spp_done;
    r.seconds = progress.elapsed_s;
    r.rel_mse = rel_mse(image, reference_);
    r.mape = mape(image, reference_);
    rows_.push_back(r);
    out_ << format_row(r) << std::flush;
}

bool ErrorLog::finish(const Image& final_image, int spp, double seconds, std::string& warning, std::string& error) {
    out_.close();
    if (rows_.empty() || final_image.width != reference_.width || final_image.height != reference_.height) return true;
    ErrorRow& last = rows_.back();
    const double e = rel_mse(final_image, reference_), m = mape(final_image, reference_);
    if (last.spp == spp && std::abs(e - last.rel_mse) <= 1e-6 * std::max(e, 1e-30)) return true;
    warning = fmt::format("the images of the passes before the last differ from the final one (relMSE {:.4g} against {:.4g}): "
                          "the integrator adds part of its estimate at the end only, so only the last row of '{}' "
                          "measures what it rendered",
                          last.rel_mse, e, path_);
    last.spp = spp;
    last.seconds = seconds;
    last.rel_mse = e;
    last.mape = m;
    std::string text = std::string(error_log_header) + "\n";
    for (const ErrorRow& r : rows_) text += format_row(r);
    return write_file_atomically(path_, text, error);
}

}  // namespace neumann
