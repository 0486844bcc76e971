// What the explorer's panels edit, and what they show: plain data, no physics and no GL.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "renderer/renderer_models.h"  // the renderer columns' enum and names (data only)
#include "sphere/sphere_model.h"  // the model's enums and names (data only)

namespace sss::ui {

struct ExplorerParams {
  int material = 8;                   // index into jensen_materials(); -1: custom
  bool rgb = true;                    // false: one (grey) channel, the red one's values
  bool linked = false;                // custom RGB: one slider drives all channels
  // Doubles, so that presets and typed values reach the physics exactly as shown.
  std::array<double, 3> sigma_s_per_mm = {0.74, 0.88, 1.01};
  std::array<double, 3> sigma_a_per_mm = {0.032, 0.17, 0.48};
  double eta = 1.3;
  double g = 0.0;                     // Henyey–Greenstein anisotropy, every channel
  double radius_mm = 10.0;            // 0.5 mm .. 10 m
  bool half_space = false;            // radius ∞
  // -1 auto: the window resolves it once at start-up to OpenCL on a GPU the OpenCL probe
  // finds, else the CPU (ExplorerApp); until then the CPU computes.
  int backend = -1;                   // -1 auto, 0 cpu, 1 opencl
  int precision = 0;                  // 0 double, 1 float (OpenCL)
  int device = 0;
  float log10_tolerance = -16.0f;     // series truncation, relative to the peak
  // The exact side's source and boundary (curves, split sphere, terminator plot); the
  // dipole side is always the paper's.
  SphereModel model;
  // Today's renderer models (core/renderer/renderer_models.h): the columns overlaid on the
  // reflectance and terminator plots, in all_renderer_columns()' order, none by default;
  // and the one on the right half of the sphere (none: the paper's dipole, as in Fig. 1).
  std::vector<RendererColumn> renderer_overlays;
  std::optional<RendererColumn> right_half;
  float exposure = 0.0f;              // stops
  bool show_planar = false;
  bool log_distance = false;
  bool monte_carlo = false;           // sample photons for the current parameters
  // The sphere view: the paper's pencil beam, or a distant light (PHYSICS.md §7).
  enum SphereSource { pencil_beam = 0, distant_light = 1, environment_light = 2 };
  int sphere_source = pencil_beam;
  // Direction towards the light, fixed to the sphere: the polar angle from the home view
  // direction (0: the light sits at the camera, 90: grazing, 180: behind the sphere) and
  // the azimuth about it, 0 towards the top of the home view, 90 towards its right.
  float light_polar_deg = 90.0f;
  float light_azimuth_deg = 0.0f;
  bool log_terminator = true;         // the terminator plot's B axis
  // The environment (issue #22): a built-in spec or a .hdr/.exr path (`sss-explorer env`),
  // its turn about its +z, and how the sphere under it is shown: the tone map (0 Drago,
  // 1 ACES, 2 linear) and an optional GGX specular layer. Only the spec is computed; the
  // rest are uniforms.
  // The shape (issue #23): the sphere of radius_mm, or an ellipsoid of these semi-axes seen
  // along its C axis, shaded from the curvature-aware tables (left) and the planar ones
  // (right), under the pencil beam at its pole or the distant light.
  bool ellipsoid = false;
  std::array<double, 3> axes_mm = {30, 10, 10};
  std::string environment = "rh01:grace";
  float environment_rotation_deg = 0.0f;
  int tone_map = 0;
  bool specular = false;
  float roughness = 0.3f;

  bool operator==(const ExplorerParams& o) const;
  bool operator!=(const ExplorerParams& o) const { return !(*this == o); }
  // Whether a change from `o` needs a new computation: the exposure and the light are
  // only uniforms, and the sphere source is left to the caller (the pencil table is
  // always computed, the lit one only when asked for).
  bool same_computation(const ExplorerParams& o) const;
  // same_computation apart from the renderer models selected: the exact and dipole results
  // of one hold for the other (the explorer then computes only the renderer columns).
  bool same_physics(const ExplorerParams& o) const;
};

// The six renderer columns in their canonical order: pbd, pbd_multiple, burley,
// burley_diffuse, burley_dmfp, directional-dipole.
const std::vector<RendererColumn>& all_renderer_columns();
// Whether `c` is overlaid; overlaying keeps the canonical order.
bool overlaid(const ExplorerParams& p, RendererColumn c);
void set_overlaid(ExplorerParams& p, RendererColumn c, bool on);
// What the right half of the sphere shows: "dipole" or the column's name.
std::string right_half_name(const ExplorerParams& p);

// A named medium of the user's (the window's saved materials): three channels and η.
struct NamedMedium {
  std::string name;
  std::array<double, 3> sigma_s_per_mm{}, sigma_a_per_mm{};
  double eta = 1.3;
};

enum class PlotMarker { none, circle, square, diamond, triangle };

// One curve of the plot: y against x, drawn in `colour` (ImGui packed ABGR).
struct PlotSeries {
  std::string label;
  unsigned colour = 0xffffffff;
  bool dashed = false;
  std::vector<double> x, y;
  bool line = true;                       // false: markers only (a scatter)
  PlotMarker marker = PlotMarker::none;
  std::vector<double> y_error = {};       // empty, or a ± bar at each point
  bool dotted = false;                    // a dotted line (third style beside solid, dashed)
  bool fit_y = true;                      // false: left out of the auto-fit's y range (an
                                          // overlay, e.g. a model's 1/r near s = 0)
};

// What the last finished computation produced, for the panels to show.
struct ExplorerStatus {
  bool computing = false;
  bool preview = false;       // the shown result is a fast preview (while dragging)
  std::string error;          // inline error: the last good result stays on screen
  std::string summary;        // compute time, terms, backend, device, error estimate
  std::string backend;        // "backend: ...": which computes, and why when chosen for the user
};

}  // namespace sss::ui
