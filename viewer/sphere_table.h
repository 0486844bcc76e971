// The 1-D tables the shaded sphere looks up, sized to what the image needs:
// - SphereTable, the pencil beam (paper Fig. 1): R over the polar angle θ from the entry
//   point, sampled densely near it (θ = θ_max t², t uniform);
// - LitTable, a distant light (PHYSICS.md §7): B/E0 over the angle γ between the normal
//   and the light, at the core's non-uniform angles (dense around the terminator).
// Both hold RGB of the exact solution and of the paper's dipole.
#pragma once

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "lighting/distant_light.h"
#include "lighting/environment.h"
#include "renderer/renderer_models.h"
#include "medium.h"
#include "sphere_profile.h"

namespace sss {

class SeriesSummer;

struct SphereTable {
  std::size_t samples = 0;
  std::vector<float> exact_rgb, dipole_rgb;  // samples × 3, Jensen's R_d = α'R, mm^-2
  double peak_luminance = 0;                 // Rec. 709 luminance at θ = 0, max of both
  std::size_t below_error = 0;  // exact samples not above their error bound (shown as 0)
  std::size_t terms = 0;        // most series terms of the three channels
  std::string summed_on;
  // The last sample's θ: π/2 covers the hemisphere seen along the beam, π every view.
  double theta_max_rad = M_PI / 2;
};

// Table samples for a sphere of `radius_px` pixels on screen: two per pixel of radius.
std::size_t table_samples_for(double radius_px);

// Samples for a table over [0, theta_max_rad] that stays smooth however far the view
// zooms: two per pixel of radius over the whole range, and at least 12 across the
// profile's own scale z0 at the entry point. Near s = z0 the step of θ = θ_max t² is
// Δs = 2 sqrt(θ_max R0 s)/(N−1) + θ_max R0/(N−1)², so N − 1 = 25 sqrt(θ_max R0 / z0) for
// the smallest z0 gives Δs = z0 (2/25 + 1/625) < z0/12. Capped at 8192.
std::size_t zoomable_table_samples(const std::vector<Medium>& rgb, double radius_mm,
                                   double radius_px, double theta_max_rad);

// Throws ParameterError on invalid media or radius (finite radius only). The exact side
// is options.model's; for the beam (divergent at s = 0 and π R0) the θ = 0 sample repeats
// the first positive one, and θ = π the one before it.
SphereTable make_sphere_table(const std::vector<Medium>& rgb, double radius_mm,
                              std::size_t samples, const ProfileOptions& options = {},
                              SeriesSummer* summer = nullptr, double theta_max_rad = M_PI / 2);

// The largest θ at which the exact or the dipole luminance is still `fraction_of_peak` of
// the peak: the extent of the glow, for framing it.
double glow_half_angle_rad(const SphereTable& table, double fraction_of_peak);

struct LitTable {
  std::vector<double> angle_deg;             // γ, increasing, 0 and 180 included
  std::vector<float> exact_rgb, dipole_rgb;  // samples × 3, B/E0 (α' included: Jensen's colours)
  double peak_luminance = 0;                 // Rec. 709 luminance, max over γ of both
  std::size_t below_error = 0;  // exact samples not above their error bound (shown as 0)
  std::size_t terms = 0;        // most series terms of the channels
  std::size_t samples() const { return angle_deg.size(); }
};

// From lit_profiles' result for one channel (grey, repeated) or three (RGB), all at the
// same angles.
LitTable make_lit_table(const std::vector<LitProfile>& channels);

// lit_profiles at lit_table_angles_deg (the core's defaults) for these channels, the
// series summed by `summer` (the CPU when null). Throws ParameterError on invalid media or
// radius (finite radius only), Cancelled when options.cancel is set.
LitTable make_lit_table(const std::vector<Medium>& rgb, double radius_mm,
                        const LitOptions& options = {}, SeriesSummer* summer = nullptr);

// An environment (issue #22) for the shaded sphere: the smooth part as the response's SH
// coefficients β_l L_lm per channel (lighting/environment_response.h), row 0 exact, row 1
// the paper's dipole, and the suns looked up in a LitTable, both in the environment's frame.
struct EnvironmentShading {
  int lmax = 0;
  // The orders the diffuse response needs: the smallest L with the bands above it, summed
  // (|β_l| times the band's rms radiance), below 1e-4 of the peak (the display resolves
  // ~4e-3): β_l falls fast, so a smooth environment's l ≤ 24 needs a few orders. The
  // specular layer reads the radiance to lmax.
  int diffuse_lmax = 0;
  std::vector<float> sh_rgb[2];  // [row]: sh_count(lmax) × 3, β_l L_lm (l of the index)
  std::vector<float> radiance_rgb;  // sh_count(lmax) × 3: L_lm itself (the specular layer)
  LitTable lit;                  // B/E0 for the suns (empty when there are none)
  std::vector<EnvironmentSun> suns;
  double peak_luminance = 0;     // Rec. 709, max over 64 × 32 normals of both rows
  std::string description;
};

// Throws ParameterError on invalid media or radius (finite only), Cancelled. `right`: a
// renderer model's lit column (renderer_lit_columns, at `renderer_tolerance`) in place of
// the dipole's row, for the split sphere's right half.
EnvironmentShading make_environment_shading(const std::vector<Medium>& rgb, double radius_mm,
                                            const Environment& env, const LitOptions& options = {},
                                            SeriesSummer* summer = nullptr,
                                            const std::optional<RendererColumn>& right = std::nullopt,
                                            double renderer_tolerance = 1e-4);

// The shading's exitance (per channel) at a normal given in the environment's frame: what the
// sphere renderer's shader computes, on the CPU (for the peak and for tests).
Rgb shade_environment(const EnvironmentShading& shading, int row, double x, double y, double z);

}  // namespace sss
