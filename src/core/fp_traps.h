// Floating-point traps, a debugging aid: with them on, the first invalid operation (a NaN made
// from numbers, e.g. 0/0, inf - inf, sqrt(-1)), division by zero or overflow raises SIGFPE at the
// instruction that caused it, instead of a NaN or inf surfacing pixels later. Off by default.
#pragma once

namespace neumann {

/// Unmasks FE_INVALID, FE_DIVBYZERO and FE_OVERFLOW on the calling thread and on every thread
/// of the task pool as it takes work (parallel.cpp), and installs a SIGFPE handler that names the
/// exception before the process dies. Call before any parallel work. Returns false where the
/// platform cannot trap (non-glibc).
bool enable_fp_traps();

/// True once enable_fp_traps() succeeded.
bool fp_traps_enabled();

/// True when the environment variable NEUMANN_FP_TRAPS is set to something other than "" or "0".
bool fp_traps_requested_by_environment();

namespace detail {
/// Called by the task pool at the start of every chunk of work: unmasks the traps on this thread
/// if they are on and it has not done so yet (one thread-local load otherwise).
void apply_fp_traps_to_this_thread();
}  // namespace detail

/// Masks the traps on this thread while it lives, if they are on (otherwise it costs one load):
/// for third-party kernels that make NaNs and infinities on purpose (Embree's traversal).
class FpTrapsOff {
  public:
    FpTrapsOff();
    ~FpTrapsOff();
    FpTrapsOff(const FpTrapsOff&) = delete;
    FpTrapsOff& operator=(const FpTrapsOff&) = delete;

  private:
    int saved_ = 0;
};

}  // namespace neumann
