#include "preview/preview_server.h"

#include <httplib.h>

#include <chrono>
#include <cmath>
#include <mutex>

#include <sys/socket.h>

#include <fmt/format.h>

#include "film/io/image_io.h"
#include "preview/preview_page.h"

namespace neumann {

namespace {

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (const unsigned char c : s) {
        if (c == '"' || c == '\\') { out += '\\'; out += char(c); }
        else if (c < 0x20) out += fmt::format("\\u{:04x}", int(c));
        else out += char(c);
    }
    return out + "\"";
}

double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

}  // namespace

bool parse_serve_address(const std::string& text, ServeAddress& out, std::string& error) {
    std::string host = "127.0.0.1", port_text = text;
    if (!text.empty() && text[0] == '[') {
        const size_t close = text.find(']');
        if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != ':') {
            error = "--serve '" + text + "' is not [IPv6]:PORT";
            return false;
        }
        host = text.substr(1, close - 1);
        port_text = text.substr(close + 2);
    } else if (const size_t colon = text.rfind(':'); colon != std::string::npos) {
        if (text.find(':') != colon) {
            error = "--serve '" + text + "': write an IPv6 address in brackets, [::1]:PORT";
            return false;
        }
        if (colon > 0) host = text.substr(0, colon);
        port_text = text.substr(colon + 1);
    }
    int port = -1;
    if (!port_text.empty() && port_text.size() <= 5 && port_text.find_first_not_of("0123456789") == std::string::npos)
        port = std::stoi(port_text);
    if (port < 0 || port > 65535 || host.empty()) {
        error = "--serve '" + text + "' is not HOST:PORT with a port from 0 to 65535 (0: any free port)";
        return false;
    }
    out.host = host;
    out.port = port;
    return true;
}

bool is_loopback_host(const std::string& host) {
    if (host == "localhost" || host == "::1") return true;
    // 127.0.0.0/8, written as four numbers.
    unsigned a, b, c, d;
    char extra;
    return std::sscanf(host.c_str(), "%u.%u.%u.%u%c", &a, &b, &c, &d, &extra) == 4 && a == 127 && b < 256 && c < 256 && d < 256;
}

struct PreviewServer::State {
    httplib::Server server;
    PreviewInfo info;
    std::mutex mutex;              // guards everything below
    PreviewProgress progress;
    std::string state = "rendering";
    Image image;                   // the latest developed image (linear)
    uint64_t version = 0;          // how many images set_image has had
    // The last PNG encoded, for this version and exposure: every client sees the same bytes.
    std::string png;
    uint64_t png_version = 0;
    double png_exposure = 0;
};

PreviewServer::PreviewServer() : state_(std::make_unique<State>()) {}
PreviewServer::~PreviewServer() { shutdown(); }

std::string PreviewServer::url() const {
    const bool v6 = host_.find(':') != std::string::npos;
    return fmt::format("http://{}{}{}:{}/", v6 ? "[" : "", host_, v6 ? "]" : "", port_);
}

bool PreviewServer::start(const ServeAddress& address, const PreviewInfo& info, std::string& error) {
    State& st = *state_;
    st.info = info;
    httplib::Server& svr = st.server;
    // Requests carry no bodies worth reading; short timeouts so that a stalled client holds a
    // server thread for a moment only, and the server stops promptly when the render ends.
    svr.set_payload_max_length(1024);
    svr.set_read_timeout(2, 0);
    svr.set_write_timeout(5, 0);
    svr.set_keep_alive_timeout(1);
    // SO_REUSEADDR only: httplib's default, SO_REUSEPORT, would let two renders share a port.
    svr.set_socket_options([](int sock) {
        int yes = 1;
        setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
    });

    svr.Get("/", [](const httplib::Request&, httplib::Response& res) {
        res.set_header("Cache-Control", "no-store");
        res.set_content(preview_page_html, "text/html; charset=utf-8");
    });
    svr.Get("/status", [&st](const httplib::Request&, httplib::Response& res) {
        std::lock_guard<std::mutex> lock(st.mutex);
        const PreviewProgress& p = st.progress;
        res.set_header("Cache-Control", "no-store");
        res.set_content(
            fmt::format("{{\"state\": {}, \"scene\": {}, \"integrator\": {}, \"output\": {}, \"width\": {}, \"height\": {}, "
                        "\"spp\": {}, \"target_spp\": {}, \"fraction\": {:.6f}, \"elapsed_s\": {:.3f}, \"eta_s\": {:.3f}, "
                        "\"samples_per_second\": {:.1f}, \"status\": {}, \"image_version\": {}}}",
                        json_string(st.state), json_string(st.info.scene), json_string(st.info.integrator),
                        json_string(st.info.output), st.info.width, st.info.height, p.spp, p.target_spp,
                        finite_or_zero(p.fraction), finite_or_zero(p.elapsed_s), finite_or_zero(p.eta_s),
                        finite_or_zero(p.samples_per_second), json_string(p.status), st.version),
            "application/json");
    });
    svr.Get("/image.png", [&st](const httplib::Request& req, httplib::Response& res) {
        double exposure = 0;
        if (req.has_param("exposure")) {
            const std::string v = req.get_param_value("exposure");
            size_t end = 0;
            try { exposure = std::stod(v, &end); } catch (const std::exception&) { end = 0; }
            if (v.empty() || end != v.size() || !std::isfinite(exposure) || std::fabs(exposure) > 20) {
                res.status = 400;
                res.set_content("exposure must be a number of stops from -20 to 20\n", "text/plain");
                return;
            }
        }
        std::lock_guard<std::mutex> lock(st.mutex);
        if (st.version == 0) {
            res.status = 503;
            res.set_header("Retry-After", "1");
            res.set_content("no pass has finished yet\n", "text/plain");
            return;
        }
        if (st.png.empty() || st.png_version != st.version || st.png_exposure != exposure) {
            const Image shown = st.info.false_color
                                    ? st.image
                                    : tonemap(st.image, st.info.exposure + float(exposure), st.info.tonemap);
            std::string bytes, error;
            if (!encode_image(shown, "png", bytes, error)) {
                res.status = 500;
                res.set_content(error + "\n", "text/plain");
                return;
            }
            st.png = std::move(bytes);
            st.png_version = st.version;
            st.png_exposure = exposure;
        }
        res.set_header("Cache-Control", "no-store");
        res.set_content(st.png, "image/png");
    });
    svr.Post("/stop", [this](const httplib::Request&, httplib::Response& res) {
        stop_.store(true);
        {
            std::lock_guard<std::mutex> lock(state_->mutex);
            if (state_->state == "rendering") state_->state = "stopping";
        }
        res.status = 202;
        res.set_content("{\"state\": \"stopping\"}", "application/json");
    });
    auto wrong_method = [](const httplib::Request&, httplib::Response& res) {
        res.status = 405;
        res.set_header("Allow", "POST");
        res.set_content("stop with POST /stop\n", "text/plain");
    };
    svr.Get("/stop", wrong_method);
    svr.Put("/stop", wrong_method);
    svr.Delete("/stop", wrong_method);
    svr.set_error_handler([](const httplib::Request&, httplib::Response& res) {
        if (res.body.empty()) res.set_content(fmt::format("HTTP {}\n", res.status), "text/plain");
    });

    const int bound = address.port == 0 ? svr.bind_to_any_port(address.host) : (svr.bind_to_port(address.host, address.port) ? address.port : -1);
    if (bound <= 0) {
        error = fmt::format("--serve: cannot listen on {}:{} (in use, or not an address of this machine)", address.host, address.port);
        return false;
    }
    port_ = bound;
    host_ = address.host;
    thread_ = std::thread([this, &svr] {
        svr.listen_after_bind();
        listening_done_.store(true);
    });
    return true;
}

void PreviewServer::set_progress(const PreviewProgress& p) {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->progress = p;
}

void PreviewServer::set_image(Image image) {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->image = std::move(image);
    ++state_->version;
}

void PreviewServer::set_finished(const std::string& how) {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->state = how;
}

void PreviewServer::shutdown() {
    if (!thread_.joinable()) return;
    // stop() only ends a loop that has begun: wait for it to be running (or to have given up).
    while (!state_->server.is_running() && !listening_done_.load())
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    state_->server.stop();
    thread_.join();
}

}  // namespace neumann
