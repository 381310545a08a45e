// What watches a render pass by pass, through RenderOptions::pass_finished: the error log
// against a reference (--reference, --error-log) and partial images (--write-partial-images).
// Each pass's image is developed once, and only when one of them needs it.
#pragma once
#include <memory>
#include <string>
#include <vector>
#include "app/error_log.h"
#include "app/render_command.h"
#include "film/io/image_io.h"
#include "film/tonemap.h"
#include "integrators/integrator.h"

namespace neumann {

/// Where the final image goes and how: partial images are written the same way.
struct OutputTarget {
    std::string path, ext;           // ext: ".exr", ".pfm", ".hdr" or ".png"
    float exposure = 0;              // for .png, as the final image
    ToneCurve tonemap = ToneCurve::Filmic;
    ImageWriteOptions write_options;  // crop window (EXR); layers are not part of partial images
};

class RenderObservers {
  public:
    /// Checks the options and opens the error log; window_w x window_h is the size of the image
    /// the render makes. False with a message (bad input: exit 2) on failure.
    bool setup(const RenderArgs& args, const OutputTarget& target, int window_w, int window_h, std::string& error);

    /// The pass_finished hook (empty when nothing watches).
    std::function<void(const RenderProgress&, const std::function<Image()>&)> hook();

    /// After the render: closes the error log, checked against the final image. Warnings (a
    /// partial image that could not be written, a corrected last row) come back for the user.
    bool finish(const RenderResult& result, std::vector<std::string>& warnings, std::string& error);

    int partial_images_written() const { return partial_written_; }

  private:
    void write_partial(const RenderProgress& p, const Image& image);

    OutputTarget target_;
    std::unique_ptr<ErrorLog> log_;
    double partial_every_s_ = 0, last_partial_s_ = 0;
    int partial_written_ = 0;
    std::vector<std::string> warnings_;
};

}  // namespace neumann
