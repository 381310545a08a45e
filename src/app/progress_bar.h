// Progress on stderr: a one-line bar redrawn in place on a terminal, or a plain line every few
// seconds when stderr is a file or a pipe (logs, CI, nohup): percent, samples/s, elapsed, ETA.
#pragma once
#include <cstdio>
#include "integrators/integrator.h"

namespace neumann {

class ProgressBar {
  public:
    enum class Mode { Off, Terminal, Lines };
    explicit ProgressBar(Mode mode, double line_interval_s = 3) : mode_(mode), line_interval_s_(line_interval_s) {}
    void update(const RenderProgress& p);
    void finish();

  private:
    Mode mode_;
    double line_interval_s_;
    double last_line_s_ = 0;
    bool drawn_ = false;
};

/// "1.5 s", "2 min 03 s", "1 h 02 min".
std::string format_duration(double seconds);

}  // namespace neumann
