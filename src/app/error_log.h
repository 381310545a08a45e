// `render --reference REF --error-log FILE.csv`: the error of the image against a reference after
// every finished pass, one CSV row per pass (pass, spp, seconds, relmse, mape), for convergence
// curves of any integrator. `compare` reads these logs back for its plots.
#pragma once
#include <fstream>
#include <optional>
#include <string>
#include <vector>
#include "core/image.h"
#include "integrators/integrator.h"

namespace neumann {

struct ErrorRow {
    int pass = 0;        // 1 for the first finished pass
    int spp = 0;         // samples per pixel (iterations, mutations per pixel) after it
    double seconds = 0;  // of rendering, as the progress reports it
    double rel_mse = 0, mape = 0;
};

/// The CSV header line, without the newline.
inline constexpr const char* error_log_header = "pass,spp,seconds,relmse,mape";

/// Reads an error log written by ErrorLog; nullopt with a message when it is missing or malformed.
std::optional<std::vector<ErrorRow>> read_error_log(const std::string& path, std::string& error);

class ErrorLog {
  public:
    /// Reads the reference and creates the log with its header. Fails (false, with a message
    /// naming the file) when the reference cannot be read, is not width x height, or the log
    /// cannot be created.
    bool open(const std::string& reference_path, const std::string& log_path, int width, int height, std::string& error);

    /// One row for a finished pass, appended to the file at once (a long render can be watched).
    void record(const RenderProgress& progress, const Image& image);

    /// Checks the last row against the image the render returned. Some integrators add part of
    /// their estimate only to the final image (sppm and ppm: the photon density), so their
    /// per-pass images differ from it; the last row is then replaced by the final image's error
    /// and the log rewritten, and a warning comes back in `warning`. False if rewriting fails.
    bool finish(const Image& final_image, int spp, double seconds, std::string& warning, std::string& error);

    const std::vector<ErrorRow>& rows() const { return rows_; }

  private:
    std::string path_;
    Image reference_;
    std::ofstream out_;
    std::vector<ErrorRow> rows_;
};

}  // namespace neumann
