// The explorer itself: panels, curves and the split sphere, one ImGui frame at a time.
// The platform (GLFW window or OSMesa) owns the context and the ImGui platform side;
// this class builds the UI and draws it with the GL renderers.
#pragma once

#include <functional>
#include <future>
#include <iosfwd>
#include <memory>
#include <string>

#include "app/explorer_compute.h"
#include "app/session.h"
#include "app/user_materials.h"
#include "app/figure_launch.h"
#include "app/mc_accumulator.h"
#include "app/speed_probe.h"
#include "gl/imgui_renderer.h"
#include "gl/sphere_renderer.h"
#include "plot.h"

namespace sss {

struct OpenClProbe;

class ExplorerApp {
 public:
  // synchronous: compute on the calling thread (headless screenshots, tests).
  // on_result, when given, runs on the worker's thread as each result is ready (the
  // window wakes its event loop with it). With the automatic backend (params.backend -1)
  // the OpenCL probe starts here on a thread of its own; synchronous, the first frame
  // waits for it (at most its time limit, once per process).
  bool init(const gl::Api& api, bool synchronous, std::string* error,
            std::function<void()> on_result = {});
  // Between ImGui::NewFrame() and ImGui::Render().
  void build_ui();
  // After ImGui::Render(): the sphere into its panel's rectangle, then the UI.
  void render(int framebuffer_width, int framebuffer_height);

  ui::ExplorerParams params;
  const ui::ExplorerStatus& status() const { return status_; }
  // The line under the plots: [computing], the backend, the last result's summary.
  std::string status_line() const;
  // Where the automatic choice and OpenCL's fallbacks are reported once (null: nowhere).
  std::ostream* log;
  ExplorerApp();
  const ComputeResult* shown() const { return shown_ ? &*shown_ : nullptr; }
  bool busy() const { return worker_ && worker_->busy(); }
  // Whether the next frames change on their own (a computation in flight, Monte Carlo
  // sampling, a measurement or figure running, a drag held): the window polls while this
  // holds and otherwise sleeps until an event.
  bool animating() const;
  // The sphere view's camera; user_camera() once the user has orbited or zoomed (until
  // then each result is framed by default: the glow for the pencil beam, else the whole
  // sphere).
  const gl::SphereCamera& camera() const { return camera_; }
  bool user_camera() const { return !camera_auto_; }
  // What a drag and the wheel on the sphere do (pixels of the sphere's view square).
  void orbit_camera(double dx_px, double dy_px, double view_width, double view_height);
  void zoom_camera(double factor, double px, double py, double view_width, double view_height);
  // The default framing for the shown result and source (what double-click restores).
  void frame_default();
  // The direction towards the light, world coordinates (from params).
  gl::Vec3 light_direction() const;
  std::uint64_t requested_generation() const { return generation_; }
  bool show_help = false;
  bool show_speed = false;  // the speed/accuracy window (F2)
  // Set by the panel's button; the platform reads the framebuffer back and calls
  // export_figure (the plot panel is cropped from it).
  bool export_requested = false;
  bool show_commands = false;  // the commands behind the view (C)
  // Headless renders (screenshot, export) set it: the status line's run times are written as
  // "– ms", so that the same view gives the same bytes (issue #24's session check).
  bool reproducible = false;

  // Sessions (issue #24): the view as JSON (app/session.h), and back. A session that does
  // not load leaves the view as it was and says why in the status.
  std::string session_text() const;
  void apply_session(const Session& session);
  bool save_session(const std::string& path, std::string* error) const;
  bool load_session(const std::string& path);
  // Undo and redo of parameter changes (Ctrl+Z, Ctrl+Shift+Z), a slider drag one step.
  bool undo();
  bool redo();
  std::size_t history_size() const { return history_.size(); }
  // A/B snapshots (issue #24): the exact curves of a result kept under a name, drawn dimmed
  // beside the live ones, with live/snapshot in the ratio plot (the snapshot interpolated
  // log-linearly onto the live distances).
  struct Snapshot {
    std::string name;
    ui::ExplorerParams params;
    std::vector<ui::PlotSeries> exact;  // per channel
    std::vector<ui::PlotSeries> terminator;  // the lit exact curves, when the light was on
    SphereTable table;                  // the pencil beam's, for the sphere's right half
  };
  // The split sphere as live | the last snapshot (pencil beam) instead of exact | dipole.
  bool sphere_against_snapshot = false;
  bool take_snapshot(const std::string& name);  // false: nothing full-accuracy shown yet
  void remove_snapshot(std::size_t i) {
    if (i < snapshots_.size()) snapshots_.erase(snapshots_.begin() + long(i));
    uploaded_ = false;
  }
  const std::vector<Snapshot>& snapshots() const { return snapshots_; }
  // The ratio series live/snapshot for each snapshot and channel (what the plot draws).
  std::vector<ui::PlotSeries> snapshot_ratios() const;
  // Each frame records the settled parameters; while `dragging` (a slider held) it waits, so
  // that the drag is one step. Public for tests.
  void record_history(bool dragging);
  // Writes <prefix>.png (the plot panel), .csv (its data, every parameter and unit in the
  // header) and .json (the parameters and the command that regenerates all three).
  // Returns the paths written, or throws std::runtime_error.
  std::vector<std::string> export_figure(const std::vector<unsigned char>& rgba_top_first,
                                         int width, int height, const std::string& prefix);
  SpeedProbe& speed_probe() { return speed_; }
  // Photons per channel behind the Monte Carlo points shown (0: none).
  std::uint64_t monte_carlo_photons() const { return mc_series_.empty() ? 0 : mc_photons_; }
  // Whether the shown Monte Carlo points are the distant light's (on the terminator plot).
  bool monte_carlo_lit() const { return mc_lit_ && !mc_series_.empty(); }

 private:
  void resolve_backend();  // the automatic backend, once the probe has answered
  void note_opencl_unavailable(const std::string& why);  // once per reason, on `log`
  void request(bool preview);
  void adopt(ComputeResult result);
  void update_monte_carlo();
  void adopt_lit_monte_carlo(const McSnapshot& snapshot);  // (re)start or stop sampling; fold the latest photons in
  void sphere_panel();        // the sphere window: framing buttons, camera and light input
  void plot_panel();          // the plot window: profiles, and the terminator plots
  bool lit_shown() const {    // the distant light is selected and computed
    return params.sphere_source == ui::ExplorerParams::distant_light && shown_ && shown_->has_lit;
  }
  bool environment_shown() const {  // the environment is selected and computed
    return params.sphere_source == ui::ExplorerParams::environment_light && shown_ &&
           shown_->has_environment;
  }

  const gl::Api* api_ = nullptr;
  gl::SphereRenderer sphere_;
  gl::ImGuiRenderer imgui_;
  std::unique_ptr<ComputeWorker> worker_;
  SpeedProbe speed_;
  FigureLauncher figures_;  // the export menu's named figures, as child processes
  std::string figure_message_;
  // Monte Carlo: sampling for shown_'s generation; its points and its sphere.
  McAccumulator mc_;
  bool mc_on_ = false;
  std::uint64_t mc_generation_ = 0, mc_photons_ = 0;
  std::string mc_message_;
  std::vector<ui::PlotSeries> mc_series_;  // on the profile plot, or the terminator plot (lit)
  bool mc_lit_ = false;                     // sampling under the distant light
  gl::SphereRenderer mc_sphere_;
  bool mc_sphere_ready_ = false, mc_uploaded_ = false;
  SphereTable mc_table_;
  LitTable mc_lit_table_;
  std::optional<ComputeResult> shown_;  // the last good result
  ui::ExplorerStatus status_;
  ui::PlotView reflectance_view_, ratio_view_, terminator_view_, terminator_ratio_view_;
  std::uint64_t generation_ = 0;
  ui::ExplorerParams requested_;
  bool requested_lit_ = false;  // the last request asked for the distant light too
  bool requested_env_ = false;  // ... and for the environment
  ui::PlotView bands_view_;
  std::vector<Snapshot> snapshots_;
  UserMaterials user_materials_ = load_user_materials();
  std::string materials_note_;
  std::vector<ui::ExplorerParams> history_;  // every settled state, oldest first
  std::size_t history_at_ = 0;               // the one on screen
  char session_path_[512] = "sss-explorer-session.json";
  void session_popups();  // Ctrl+S / Ctrl+O: the path, then save or open
  bool was_dragging_ = false, first_ = true, uploaded_ = false;
  gl::SphereCamera camera_;
  bool camera_auto_ = true;     // the user has not moved the camera since the last reset
  bool sphere_held_ = false;    // a mouse drag on the sphere in progress
  int framed_source_ = -1;      // the source the default framing was made for
  int opencl_devices_ = -1;  // not yet enumerated
  std::future<const OpenClProbe*> probe_;  // the window's probe, started by init
  int auto_backend_ = -1, auto_device_ = -1;  // what the automatic choice set
  std::string auto_note_, logged_fallback_;
  float sphere_rect_[4] = {0, 0, 0, 0};  // x, y, w, h in ImGui pixels: the sphere panel
  float view_rect_[4] = {0, 0, 0, 0};    // the split sphere's own square within it
  float plot_rect_[4] = {0, 0, 0, 0};
};

}  // namespace sss
