// Turning the panels' parameters into what the explorer shows: the curves and the sphere
// table, computed off the UI thread by a latest-request-wins worker.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "explorer_params.h"
#include "sphere_table.h"

namespace sss {

struct ComputeRequest {
  ui::ExplorerParams params;
  bool preview = false;            // while dragging: tolerance 1e-8, fewer samples
  std::size_t table_samples = 512; // sized to the sphere's pixels
  std::uint64_t generation = 0;
};

struct ComputeResult {
  std::uint64_t generation = 0;
  ui::ExplorerParams params;       // what this was computed from (exports use these)
  bool preview = false;
  std::string error;               // non-empty: nothing else is valid
  std::vector<ui::PlotSeries> reflectance, ratio;
  std::vector<Profile> profiles;   // per channel, at the curves' distances (for export)
  bool has_sphere = false;         // false for the half-space
  SphereTable table;
  double milliseconds = 0;
  std::string summary;
};

// Synchronous: what the worker runs, and what the headless paths call directly. Throws
// Cancelled when `cancel` becomes true.
ComputeResult compute_explorer(const ComputeRequest& request,
                               const std::atomic<bool>* cancel = nullptr);

class ComputeWorker {
 public:
  ComputeWorker();
  ~ComputeWorker();
  // Replaces any request not yet started, and cancels the one in progress unless both
  // are previews (then the running preview finishes, so dragging keeps showing results).
  void submit(ComputeRequest request);
  // The newest finished result, once.
  std::optional<ComputeResult> take();
  bool busy() const;

 private:
  void run();
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<ComputeRequest> pending_;
  std::optional<ComputeResult> done_;
  bool working_ = false, working_preview_ = false, stop_ = false;
  std::atomic<bool> cancel_{false};  // set when a newer request arrives mid-computation
  std::thread thread_;
};

}  // namespace sss
