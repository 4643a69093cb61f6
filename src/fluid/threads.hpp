#pragma once
// Threads for the fluid's loops over independent items (cells, faces, fines).
#include <omp.h>

#include <algorithm>
#include <cstddef>

namespace dfmdem::fluid {

// The process's OpenMP threads for a loop of n items, one below a size where
// a team's start-up (~10 us) is not paid back. Every such loop gives the
// same bits on any thread count.
inline int loop_threads(std::size_t n) { return n >= 2048 ? std::max(1, omp_get_max_threads()) : 1; }

}  // namespace dfmdem::fluid
