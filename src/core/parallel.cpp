#include "core/parallel.h"

#include "core/fp_traps.h"

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_invoke.h>
#include <oneapi/tbb/task_arena.h>

#include <mutex>
#include <thread>

namespace neumann {

namespace {
std::mutex g_mutex;
std::unique_ptr<tbb::global_control> g_control;
int g_threads = 0;
}  // namespace

void set_thread_count(int n) {
    std::lock_guard<std::mutex> lock(g_mutex);
    int cores = tbb::info::default_concurrency();
    g_threads = n <= 0 ? cores : n;
    g_control = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(g_threads));
}

int thread_count() {
    std::lock_guard<std::mutex> lock(g_mutex);
    return g_threads > 0 ? g_threads : tbb::info::default_concurrency();
}

void parallel_for(int64_t begin, int64_t end, const std::function<void(int64_t)>& body, int64_t grain) {
    if (end <= begin) return;
    if (end - begin <= grain || thread_count() == 1) {
        for (int64_t i = begin; i < end; ++i) body(i);
        return;
    }
    tbb::parallel_for(tbb::blocked_range<int64_t>(begin, end, size_t(std::max<int64_t>(1, grain))),
                      [&](const tbb::blocked_range<int64_t>& r) {
                          detail::apply_fp_traps_to_this_thread();
                          for (int64_t i = r.begin(); i < r.end(); ++i) body(i);
                      });
}

void parallel_invoke(const std::function<void()>& a, const std::function<void()>& b) {
    if (thread_count() == 1) { a(); b(); return; }
    tbb::parallel_invoke([&] { detail::apply_fp_traps_to_this_thread(); a(); },
                         [&] { detail::apply_fp_traps_to_this_thread(); b(); });
}

int this_thread_index() {
    int i = tbb::this_task_arena::current_thread_index();
    return i < 0 ? 0 : i;
}

int max_thread_index() {
    return std::max(tbb::this_task_arena::max_concurrency(), thread_count()) + 1;
}

}  // namespace neumann
