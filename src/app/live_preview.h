// `neumann render --serve HOST:PORT`: the render command's side of the live preview
// (src/preview/): starts the server, feeds it the progress and, after finished passes, the
// developed image, and hands the render the stop button's flag. A build without cpp-httplib
// refuses --serve with a message.
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "app/render_command.h"
#include "core/image.h"
#include "film/tonemap.h"
#include "integrators/integrator.h"

namespace neumann {

struct LivePreviewInfo {
    std::string scene, integrator, output;
    int width = 0, height = 0;
    float exposure = 0;
    ToneCurve tonemap = ToneCurve::Filmic;
    bool false_color = false;
};

class LivePreview {
  public:
    LivePreview();
    ~LivePreview();

    /// Starts serving when args.serve is set (nothing otherwise). False with a message: a bad
    /// address, a non-loopback one without --serve-remote, a port in use, or no preview in this build.
    bool setup(const RenderArgs& args, const LivePreviewInfo& info, std::string& error);
    bool active() const;
    std::string url() const;
    /// For RenderOptions::stop (nullptr when inactive).
    const std::atomic<bool>* stop_flag() const;
    bool stop_requested() const;

    void progress(const RenderProgress& p, int target_spp);
    /// After a finished pass: develops the image when the page's last one is older than a quarter
    /// of a second (developing costs a pass over the film).
    void pass_finished(const RenderProgress& p, const std::function<Image()>& develop);
    /// The render's last image and how it ended ("finished", "stopped", "interrupted").
    void finished(const Image& image, const std::string& how);

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace neumann
