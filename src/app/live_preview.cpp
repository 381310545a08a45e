#include "app/live_preview.h"

#ifdef NEU_HAVE_PREVIEW
#include "preview/preview_server.h"
#endif

namespace neumann {

#ifdef NEU_HAVE_PREVIEW

struct LivePreview::Impl {
    PreviewServer server;
    double last_image_s = -1;
};

namespace {
PreviewProgress to_preview(const RenderProgress& p, int target_spp) {
    PreviewProgress q;
    q.spp = p.spp_done;
    q.target_spp = target_spp;
    q.fraction = p.fraction;
    q.elapsed_s = p.elapsed_s;
    q.eta_s = p.eta_s;
    q.samples_per_second = p.samples_per_second;
    q.status = p.status;
    return q;
}
}  // namespace

bool LivePreview::setup(const RenderArgs& args, const LivePreviewInfo& info, std::string& error) {
    if (!args.serve) return true;
    ServeAddress address;
    if (!parse_serve_address(*args.serve, address, error)) return false;
    if (!is_loopback_host(address.host) && !args.serve_remote) {
        error = "--serve " + *args.serve + " is not a loopback address: anyone who can reach it could watch "
                "and stop the render; add --serve-remote to allow that";
        return false;
    }
    impl_ = std::make_unique<Impl>();
    const PreviewInfo pi{info.scene, info.integrator, info.output, info.width, info.height, info.exposure, info.tonemap, info.false_color};
    if (!impl_->server.start(address, pi, error)) {
        impl_.reset();
        return false;
    }
    return true;
}

bool LivePreview::active() const { return impl_ != nullptr; }
std::string LivePreview::url() const { return impl_ ? impl_->server.url() : std::string(); }
const std::atomic<bool>* LivePreview::stop_flag() const { return impl_ ? impl_->server.stop_flag() : nullptr; }
bool LivePreview::stop_requested() const { return impl_ && impl_->server.stop_requested(); }

void LivePreview::progress(const RenderProgress& p, int target_spp) {
    if (impl_) impl_->server.set_progress(to_preview(p, target_spp));
}

void LivePreview::pass_finished(const RenderProgress& p, const std::function<Image()>& develop) {
    if (!impl_) return;
    if (impl_->last_image_s >= 0 && p.elapsed_s - impl_->last_image_s < 0.25) return;
    impl_->last_image_s = p.elapsed_s;
    impl_->server.set_image(develop());
}

void LivePreview::finished(const Image& image, const std::string& how) {
    if (!impl_) return;
    if (!image.empty()) impl_->server.set_image(image);
    impl_->server.set_finished(how);
}

#else  // a build without cpp-httplib

struct LivePreview::Impl {};

bool LivePreview::setup(const RenderArgs& args, const LivePreviewInfo&, std::string& error) {
    if (!args.serve) return true;
    error = "--serve: this neumann was built without the live preview (cpp-httplib was not found; "
            "apt-get install libcpp-httplib-dev, then build again)";
    return false;
}
bool LivePreview::active() const { return false; }
std::string LivePreview::url() const { return {}; }
const std::atomic<bool>* LivePreview::stop_flag() const { return nullptr; }
bool LivePreview::stop_requested() const { return false; }
void LivePreview::progress(const RenderProgress&, int) {}
void LivePreview::pass_finished(const RenderProgress&, const std::function<Image()>&) {}
void LivePreview::finished(const Image&, const std::string&) {}

#endif

LivePreview::LivePreview() = default;
LivePreview::~LivePreview() = default;

}  // namespace neumann
