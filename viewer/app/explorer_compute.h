// Turning the panels' parameters into what the explorer shows: the curves and the sphere
// table, computed off the UI thread by a latest-request-wins worker.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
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
  double sphere_radius_px = 236;   // the sphere's radius on screen, at zoom 1
  // Also the sphere under a distant light and the terminator plot (PHYSICS.md §7).
  bool lit = false;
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
  SphereTable table;               // over θ in [0, π]: every orbit and zoom of the view
  // When the request asked for it (finite radius only): B(γ)/E0 per channel at the lit
  // table's angles, that table, and the terminator plot drawn from the same profiles.
  bool has_lit = false;
  std::vector<LitProfile> lit;
  LitTable lit_table;
  std::vector<ui::PlotSeries> terminator, terminator_ratio;
  double milliseconds = 0;
  std::string summary;
};

// Synchronous: what the worker runs, and what the headless paths call directly. Throws
// Cancelled when `cancel` becomes true.
ComputeResult compute_explorer(const ComputeRequest& request,
                               const std::atomic<bool>* cancel = nullptr);

class ComputeWorker {
 public:
  // on_finished, when given, runs on the worker's thread after each finished result.
  explicit ComputeWorker(std::function<void()> on_finished = {});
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
  std::function<void()> on_finished_;
  std::thread thread_;
};

}  // namespace sss
