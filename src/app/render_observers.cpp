#include "app/render_observers.h"

#include <cmath>

#include <fmt/format.h>

namespace neumann {

bool RenderObservers::setup(const RenderArgs& args, const OutputTarget& target, int window_w, int window_h, std::string& error) {
    target_ = target;
    if (args.reference.has_value() != args.error_log.has_value()) {
        error = args.reference ? "--reference needs --error-log FILE.csv (where the errors go)"
                               : "--error-log needs --reference REF (the image to measure against)";
        return false;
    }
    if (args.partial_every_s) {
        if (!(*args.partial_every_s > 0) || !std::isfinite(*args.partial_every_s)) {
            error = fmt::format("--write-partial-images must be a number of seconds > 0, got {}", *args.partial_every_s);
            return false;
        }
        partial_every_s_ = *args.partial_every_s;
    }
    if (args.reference) {
        log_ = std::make_unique<ErrorLog>();
        if (!log_->open(*args.reference, *args.error_log, window_w, window_h, error)) return false;
    }
    return true;
}

std::function<void(const RenderProgress&, const std::function<Image()>&)> RenderObservers::hook() {
    if (!log_ && partial_every_s_ <= 0) return {};
    return [this](const RenderProgress& p, const std::function<Image()>& develop) {
        const bool partial = partial_every_s_ > 0 && p.elapsed_s - last_partial_s_ >= partial_every_s_;
        if (!log_ && !partial) return;
        const Image image = develop();
        if (log_) log_->record(p, image);
        if (partial) {
            last_partial_s_ = p.elapsed_s;
            write_partial(p, image);
        }
    };
}

void RenderObservers::write_partial(const RenderProgress& p, const Image& image) {
    // The same path as the final image, written to a temporary file and renamed like it; EXR
    // says in its header that it is partial, with how many samples and how long.
    ImageWriteOptions options = target_.write_options;
    options.channels = nullptr;
    options.attributes = {{"neumann:partial", "true"},
                          {"neumann:spp", std::to_string(p.spp_done)},
                          {"neumann:seconds", fmt::format("{:.3f}", p.elapsed_s)}};
    const Image out = target_.ext == ".png" ? tonemap(image, target_.exposure, target_.tonemap) : image;
    std::string error;
    if (write_image(target_.path, out, error, options)) ++partial_written_;
    else if (warnings_.empty()) warnings_.push_back("partial image not written: " + error);
}

bool RenderObservers::finish(const RenderResult& result, std::vector<std::string>& warnings, std::string& error) {
    warnings.insert(warnings.end(), warnings_.begin(), warnings_.end());
    if (!log_) return true;
    std::string warning;
    const bool ok = log_->finish(result.image, result.spp, result.seconds, warning, error);
    if (!warning.empty()) warnings.push_back(warning);
    return ok;
}

}  // namespace neumann
