// body(i) for i < n on every hardware thread; each i is written by one thread only. Stops
// taking new work when *cancel is set, then throws Cancelled (sphere_series.h).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

#include "sphere_series.h"

namespace sss {

template <class Body>
void parallel_for(std::size_t n, const Body& body, const std::atomic<bool>* cancel = nullptr) {
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      if (cancel && cancel->load(std::memory_order_relaxed)) return;
      body(i);
    }
  };
  const unsigned threads =
      static_cast<unsigned>(std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()), n));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
}

}  // namespace sss
