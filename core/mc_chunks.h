// The CPU walks' photon loop, shared by the sphere's, the environment's and the ellipsoid's
// tallies (monte_carlo*.cpp): photons in chunks of kChunk claimed by every hardware thread,
// each chunk tallied on its own and merged into the total in chunk order, so that the sums,
// hence every bit of the result, are the same for any number of threads and any timing
// (only chunks finished out of order wait, a few per thread).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "monte_carlo.h"
#include "sphere_series.h"  // Cancelled

namespace sss {

// `trace(chunk, begin, end)` tallies photons [begin, end) (indices from 0) into `chunk`, a
// copy of `empty`; Tally::merge(const Tally&) adds one into another. Throws Cancelled once
// *cancel is set (checked between chunks).
template <class Tally, class Trace>
void tally_in_chunks(std::uint64_t photons, const Tally& empty, Tally& total, Trace&& trace,
                     const McProgress& progress, const std::atomic<bool>* cancel) {
  constexpr std::uint64_t kChunk = 4096;  // photons per claim: progress and balance
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::atomic<std::uint64_t> next{0}, done{0};
  std::mutex merge_mutex;
  std::map<std::uint64_t, Tally> finished;  // chunks waiting for an earlier one
  std::uint64_t next_merge = 0;
  auto work = [&] {
    for (;;) {
      if (cancel && cancel->load(std::memory_order_relaxed)) break;
      const std::uint64_t begin = next.fetch_add(kChunk);
      if (begin >= photons) break;
      const std::uint64_t end = std::min(photons, begin + kChunk);
      Tally chunk = empty;
      trace(chunk, begin, end);
      const std::uint64_t now = done.fetch_add(end - begin) + (end - begin);
      std::lock_guard<std::mutex> lock(merge_mutex);
      finished.emplace(begin / kChunk, std::move(chunk));
      for (auto first = finished.begin(); first != finished.end() && first->first == next_merge;
           first = finished.erase(first), ++next_merge)
        total.merge(first->second);
      if (progress) progress(now, photons);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (cancel && cancel->load()) throw Cancelled();
}

}  // namespace sss
