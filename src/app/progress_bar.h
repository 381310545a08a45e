// A one-line progress bar on stderr: percent, samples/s, elapsed time and ETA.
#pragma once
#include <cstdio>
#include "integrators/integrator.h"

namespace neumann {

class ProgressBar {
  public:
    explicit ProgressBar(bool enabled) : enabled_(enabled) {}
    void update(const RenderProgress& p);
    void finish();

  private:
    bool enabled_;
    bool drawn_ = false;
};

/// "1.5 s", "2 min 03 s", "1 h 02 min".
std::string format_duration(double seconds);

}  // namespace neumann
