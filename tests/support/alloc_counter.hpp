#pragma once
// Counts heap allocations made by the calling thread between start() and stop(). The test
// binary interposes malloc & co. (alloc_counter.cpp), so allocations from any library,
// Eigen's aligned_malloc and operator new included, are seen.
#include <cstddef>

namespace tauguard::test {

struct AllocationCounter {
  static void start();
  /// \return the number of allocations since start()
  static long stop();
};

}  // namespace tauguard::test
