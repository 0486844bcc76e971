// The 1-D table over θ that the shaded sphere looks up: the visible hemisphere only,
// sized to the sphere's on-screen resolution and sampled densely near the entry point
// (θ = (π/2) t², t uniform), RGB of the exact solution and of the paper's dipole.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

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
};

// Table samples for a sphere of `radius_px` pixels on screen: two per pixel of radius.
std::size_t table_samples_for(double radius_px);

// Throws ParameterError on invalid media or radius (finite radius only).
SphereTable make_sphere_table(const std::vector<Medium>& rgb, double radius_mm,
                              std::size_t samples, const ProfileOptions& options = {},
                              SeriesSummer* summer = nullptr);

}  // namespace sss
