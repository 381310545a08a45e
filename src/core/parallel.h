// The one task pool (oneTBB underneath). Nothing else in neumann creates threads.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>

namespace neumann {

/// Sets the number of worker threads for the rest of the process (0 = all cores).
void set_thread_count(int n);
/// Number of threads parallel_for may use.
int thread_count();

/// Runs body(i) for i in [begin, end), in parallel, in chunks of at least grain items.
/// The order of calls is unspecified; results must not depend on it.
void parallel_for(int64_t begin, int64_t end, const std::function<void(int64_t)>& body, int64_t grain = 1);

/// Runs a() and b() possibly in parallel and waits for both (recursive builds).
void parallel_invoke(const std::function<void()>& a, const std::function<void()>& b);

/// Index of the calling thread in [0, max_thread_index()); for per-thread scratch buffers.
int this_thread_index();
int max_thread_index();

}  // namespace neumann
