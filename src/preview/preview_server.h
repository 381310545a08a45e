// The live preview of `neumann render --serve HOST:PORT`: a small HTTP server (cpp-httplib) on
// threads of its own that shows the converging image in a browser, with the progress, an exposure
// slider and a stop button. The render hands it each developed image and its progress; the page
// asks for them. It never touches the render's state: the stop button only sets a flag that the
// render driver reads between passes (RenderOptions::stop).
//
//   GET  /            the page (preview_page.h)
//   GET  /status      JSON: state, spp, fraction, elapsed, ETA, samples/s, image version, ...
//   GET  /image.png   the latest image, tone-mapped; ?exposure=STOPS (added to the scene's)
//   POST /stop        ends the render after the pass under way; the output is written
// Anything else is a 4xx: an unknown path 404, a wrong method 405, a bad query 400, a body 413.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "core/image.h"
#include "film/tonemap.h"

namespace neumann {

/// Where --serve listens: a host (name or address) and a port (0: any free one).
struct ServeAddress {
    std::string host = "127.0.0.1";
    int port = 0;
};

/// Parses "HOST:PORT", "[IPv6]:PORT" or ":PORT"/"PORT" (loopback). False with a message.
bool parse_serve_address(const std::string& text, ServeAddress& out, std::string& error);
/// True for 127.0.0.0/8, ::1 and "localhost": addresses only this machine can reach.
bool is_loopback_host(const std::string& host);

/// What the page shows besides the image; the render's progress, in the preview's own words so
/// that this folder does not depend on the integrators.
struct PreviewProgress {
    int spp = 0;                 // samples per pixel (iterations, mutations) finished
    int target_spp = 0;          // 0: none (a time budget only)
    double fraction = 0;         // of the sample or time budget
    double elapsed_s = 0;
    double eta_s = 0;
    double samples_per_second = 0;
    std::string status;          // the integrator's own words, or empty
};

struct PreviewInfo {
    std::string scene, integrator, output;
    int width = 0, height = 0;
    float exposure = 0;          // the scene's, in stops; the slider adds to it
    ToneCurve tonemap = ToneCurve::Filmic;
    bool false_color = false;    // the cost view's heat map: shown as it is
};

class PreviewServer {
  public:
    PreviewServer();
    ~PreviewServer();
    PreviewServer(const PreviewServer&) = delete;
    PreviewServer& operator=(const PreviewServer&) = delete;

    /// Binds and starts serving on a thread of its own. False with a message (address in use, ...).
    bool start(const ServeAddress& address, const PreviewInfo& info, std::string& error);
    /// The port it listens on (the one the system chose for port 0).
    int port() const { return port_; }
    std::string url() const;

    void set_progress(const PreviewProgress& p);
    /// A newly developed linear image (after a finished pass).
    void set_image(Image image);
    /// The render has ended (finished, stopped or interrupted); the page says so.
    void set_finished(const std::string& how);

    /// Set by POST /stop; RenderOptions::stop points here.
    const std::atomic<bool>* stop_flag() const { return &stop_; }
    bool stop_requested() const { return stop_.load(); }

    /// Stops listening and joins the server's threads (also done by the destructor).
    void shutdown();

  private:
    struct State;
    std::unique_ptr<State> state_;
    std::atomic<bool> stop_{false};
    std::atomic<bool> listening_done_{false};  // the server's loop has returned
    std::thread thread_;
    int port_ = 0;
    std::string host_;
};

}  // namespace neumann
