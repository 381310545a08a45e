#include "core/fp_traps.h"

#include <atomic>
#include <cfenv>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <unistd.h>

namespace neumann {

namespace {

constexpr int k_traps = FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW;
std::atomic<bool> g_enabled{false};

void write_str(const char* s) { (void)!::write(2, s, std::strlen(s)); }

// Async-signal-safe: only write() and the default action.
void on_sigfpe(int, siginfo_t* info, void*) {
    const char* what = "floating-point exception";
    switch (info->si_code) {
        case FPE_FLTINV: what = "invalid operation (FE_INVALID: a NaN made from numbers)"; break;
        case FPE_FLTDIV: what = "division by zero (FE_DIVBYZERO)"; break;
        case FPE_FLTOVF: what = "overflow (FE_OVERFLOW)"; break;
        case FPE_INTDIV: what = "integer division by zero"; break;
        default: break;
    }
    write_str("neumann: floating-point trap: ");
    write_str(what);
    write_str(" (--fp-traps / NEUMANN_FP_TRAPS); run under a debugger to see where\n");
    // Returning re-runs the faulting instruction under the default action, which ends the
    // process with SIGFPE (and a core dump where enabled) at the right place.
    std::signal(SIGFPE, SIG_DFL);
}

// Per thread: the traps were unmasked here (a thread that masked them itself, FpTrapsOff, restores
// them on its own).
thread_local bool t_applied = false;

}  // namespace

bool enable_fp_traps() {
#if defined(__GLIBC__)
    struct sigaction sa{};
    sa.sa_sigaction = on_sigfpe;
    sa.sa_flags = SA_SIGINFO;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGFPE, &sa, nullptr);
    std::feclearexcept(FE_ALL_EXCEPT);
    feenableexcept(k_traps);
    t_applied = true;
    g_enabled = true;
    return true;
#else
    return false;
#endif
}

bool fp_traps_enabled() { return g_enabled; }

void detail::apply_fp_traps_to_this_thread() {
#if defined(__GLIBC__)
    if (t_applied || !g_enabled.load(std::memory_order_relaxed)) return;
    feenableexcept(k_traps);
    t_applied = true;
#endif
}

bool fp_traps_requested_by_environment() {
    const char* v = std::getenv("NEUMANN_FP_TRAPS");
    return v && *v && std::strcmp(v, "0") != 0;
}

FpTrapsOff::FpTrapsOff() {
#if defined(__GLIBC__)
    if (!g_enabled.load(std::memory_order_relaxed)) return;
    saved_ = fegetexcept();
    if (saved_) fedisableexcept(saved_);
#endif
}

FpTrapsOff::~FpTrapsOff() {
#if defined(__GLIBC__)
    if (saved_) {
        std::feclearexcept(saved_);
        feenableexcept(saved_);
    }
#endif
}

}  // namespace neumann
