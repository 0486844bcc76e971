// Turning the panels' parameters into what the explorer shows: the curves and the sphere
// table, computed off the UI thread by a latest-request-wins worker.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/renderer_overlays.h"
#include "explorer_params.h"
#include "shape_table.h"
#include "sphere_table.h"

namespace sss {

struct ComputeResult;

struct ComputeRequest {
  ui::ExplorerParams params;
  bool preview = false;            // while dragging: tolerance 1e-8, fewer samples
  double sphere_radius_px = 236;   // the sphere's radius on screen, at zoom 1
  // Also the sphere under a distant light and the terminator plot (PHYSICS.md §7).
  bool lit = false;
  // Also the sphere under params.environment and the band-factor plot (issue #22).
  bool environment = false;
  std::uint64_t generation = 0;
  // The result on screen, when its physics is this request's (same_physics, the same
  // preview flag): what it holds is taken over and only what is missing is computed (a
  // renderer column ticked, the right half changed, the distant light asked for).
  std::shared_ptr<const ComputeResult> previous;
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
  // When the request asked for the environment (finite radius only): the shading the sphere
  // renderer draws and the plot of β_l(R0)/β_l(∞) per channel, exact and dipole.
  // params.ellipsoid (finite radius, not the environment): the tables its renderer reads.
  bool has_shape = false;
  ShapePencilTable shape_pencil;
  ShapeLitTable shape_lit;
  bool has_environment = false;
  EnvironmentShading environment;
  std::vector<ui::PlotSeries> bands;
  // The renderer models the scene shows (params.renderer_overlays and params.right_half),
  // no others: per column the curves' values (overlays) and, with the distant light, B/E0
  // at the lit table's angles; the overlays' plot curves, one colour per column.
  std::vector<RendererCurves> renderer;
  std::vector<ui::PlotSeries> renderer_reflectance, renderer_terminator;
  // Under the distant light, renderer columns still without their B/E0: a preview leaves
  // them to the full result, a stage (compute_explorer's on_stage) to later stages.
  bool renderer_pending = false;
  double renderer_done = 1;     // a stage: the fraction integrated of the column in progress
  bool lit_right_half = false;  // lit_table.dipole_rgb holds params.right_half's column
  // table.dipole_rgb and lit_table.dipole_rgb hold the right half: the paper's dipole, or
  // params.right_half's column. The pencil table's dipole, kept whatever the right half.
  std::vector<float> paper_dipole_rgb;
  double paper_peak_luminance = 0;
  double milliseconds = 0;
  std::string summary;
  // What the scene needs (issue #24): how far the planar dipole and each overlaid renderer
  // model stay within 1/5/10 % of the exact curve, first channel.
  std::string needs;
  std::string opencl_fallback;  // OpenCL was asked for but unavailable: why (the CPU summed)
};

// Whether `previous` may serve `request` (ComputeRequest::previous).
bool reusable(const ComputeResult& previous, const ComputeRequest& request);

// Synchronous: what the worker runs, and what the headless paths call directly. Throws
// Cancelled when `cancel` becomes true. on_stage, when given, receives a displayable
// result (renderer_pending set) before each costly renderer column under the light (pbd,
// directional dipole: seconds for a whole table); the returned result is complete.
ComputeResult compute_explorer(const ComputeRequest& request,
                               const std::atomic<bool>* cancel = nullptr,
                               const std::function<void(const ComputeResult&)>& on_stage = {});

class ComputeWorker {
 public:
  // on_finished, when given, runs on the worker's thread after each finished result.
  explicit ComputeWorker(std::function<void()> on_finished = {});
  ~ComputeWorker();
  // Replaces any request not yet started, and cancels the one in progress unless both
  // are previews (then the running preview finishes, so dragging keeps showing results).
  void submit(ComputeRequest request);
  // The newest finished result, once: a stage of a computation in progress (its renderer
  // models under the light still coming), or a whole one.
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
