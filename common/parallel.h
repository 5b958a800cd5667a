// Deterministic parallel loops: work item i always writes slot i, so the result is the
// same for any thread count; only the order of execution varies.
#pragma once

#include <cstddef>
#include <functional>

namespace ra {

// Number of threads to use when the caller asks for 0 ("all cores").
int DefaultThreads();

// Runs body(i) for i in [0, n) on up to `threads` threads (0 = all cores). Items are
// handed out one at a time from a shared counter, so long and short items balance.
void ParallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& body);

}  // namespace ra
