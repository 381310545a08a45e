// How much work each progressive pass takes, shared by the render drivers (pixel_integrator.cpp,
// mlt/markov_chain.cpp): passes grow towards about half a second, so that their overhead is small
// and a time budget is met closely, and with a time budget a pass starts only when it is predicted
// to end inside it. Only whole passes reach the image, so none of this changes what a sample is.
#pragma once
#include <algorithm>
#include <chrono>
#include <functional>
#include <string>
#include "core/process_group.h"
#include "integrators/integrator.h"

namespace neumann {

class PassPlanner {
  public:
    /// max_pass: the most samples (per pixel) one pass may take.
    PassPlanner(const RenderOptions& o, int max_pass)
        : budget_s_(o.time_budget_s),
          target_(o.spp > 0 ? o.spp : (o.time_budget_s > 0 ? (1 << 30) : 1)),
          max_pass_(std::max(1, std::min(o.max_pass_spp, max_pass))) {}

    /// The samples per pixel the render aims for (with only a time budget: effectively unbounded).
    int target() const { return target_; }
    bool unbounded() const { return target_ == (1 << 30); }

    /// Samples of the next pass after `done` in elapsed_s seconds; 0: stop here.
    int next(int done, double elapsed_s) const {
        if (done >= target_) return 0;
        int n = std::min({size_, target_ - done, max_pass_});
        if (budget_s_ > 0 && done > 0) {
            const double per_sample = last_s_ / double(last_n_);
            const int affordable = int((budget_s_ - elapsed_s) / std::max(per_sample, 1e-9));
            if (affordable < 1) return 0;
            n = std::min(n, affordable);
        }
        return n;
    }
    /// A pass of n samples finished in seconds.
    void finished(int n, double seconds) {
        last_s_ = std::max(seconds, 1e-6);
        last_n_ = std::max(n, 1);
        size_ = n;
        if (last_s_ < 0.25) size_ = std::min(size_ * 2, 4096);
        else if (last_s_ > 1.0 && size_ > 1) size_ = std::max(1, size_ / 2);
    }

  private:
    double budget_s_;
    int target_, max_pass_;
    int size_ = 1, last_n_ = 1;
    double last_s_ = 0;
};

/// The size of the next pass, as every render driver decides it: 0 to stop (the budget is spent,
/// or RenderOptions::stop asked for it), -1 when Ctrl-C cancels the render, else the planner's
/// choice. In a distributed render rank 0 decides for every rank.
inline int decide_next_pass(const PassPlanner& planner, const RenderOptions& o, int spp_done, double elapsed_s, bool cancelled) {
    int n = stop_requested(o, spp_done) ? 0 : planner.next(spp_done, elapsed_s);
    if (n > 0 && cancelled) n = -1;
    return distributed(o.group) ? o.group->broadcast(n) : n;
}

/// The progress line's numbers from samples per pixel reached so far (fractional inside a pass).
inline RenderProgress make_progress(const RenderOptions& o, double elapsed_s, int spp_done, double spp_progress,
                                    double pixels, const std::string& status) {
    RenderProgress p;
    p.elapsed_s = elapsed_s;
    p.spp_done = spp_done;
    p.samples_per_second = spp_progress * pixels / std::max(elapsed_s, 1e-9);
    const double f_spp = o.spp > 0 ? spp_progress / o.spp : 0;
    const double f_time = o.time_budget_s > 0 ? elapsed_s / o.time_budget_s : 0;
    p.fraction = std::min(1.0, std::max(f_spp, f_time));
    p.eta_s = p.fraction > 0 ? elapsed_s * (1 - p.fraction) / p.fraction : 0;
    p.status = status;
    return p;
}

}  // namespace neumann
