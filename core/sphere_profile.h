// A reflectance profile against geodesic distance: the exact sphere solution with its
// error estimate, beside the dipole variants. Reflectance per unit source power (mm^-2).
#pragma once

#include <atomic>
#include <cstddef>
#include <string>
#include <vector>

#include "medium.h"
#include "sphere/sphere_model.h"

namespace sss {

struct ProfileOptions {
  // Truncation: Σ_{m>M} c_m ≤ tolerance · 4π R_free(0), so the truncation error at every
  // angle is below tolerance × the profile's peak.
  double tolerance = 1e-16;
  std::size_t max_terms = std::size_t{1} << 26;
  // Checked between blocks of coefficients and between channels: when set, the call
  // throws Cancelled (sphere_series.h). Lets a newer request supersede a long one.
  const std::atomic<bool>* cancel = nullptr;
  // False: the exact solution only, the dipole vectors left empty (benchmarks that
  // compare series evaluations; on a sphere the dipoles are a third of a small profile).
  bool dipoles = true;
  // The exact column's source and boundary (sphere/sphere_model.h); the default is the
  // paper's. A beam's profile diverges at s = 0, which is refused.
  SphereModel model;
};

// The robin beam's series is truncated at max(tolerance, kBeamToleranceFloor) of the free
// term one transport length from entry: its rest falls only algebraically (like m^{−5}
// after the Kummer terms of sphere/model_series.h), so each decade costs orders; 1e-10
// resolves the profile down to 1e-10 of its peak wherever Bernstein's factor (√ sin θ)
// helps, as the point source does. The extrapolated beam's series falls geometrically and
// takes `tolerance` as it is.
constexpr double kBeamToleranceFloor = 1e-10;
// Relative target of the beam's free term (a depth integral per sample): far inside the
// series' floor, and a free term known to 1e-10 of itself resolves it wherever it shows.
constexpr double kBeamFreeTolerance = 1e-10;
// Relative target of the single-scattering term's depth integral per sample (model
// option +ss): the same as the beam's free term, for the same reason.
constexpr double kSingleScatteringTolerance = 1e-10;

struct Profile {
  MediumQuantities quantities;
  double radius_mm = 0;  // +inf: half-space
  std::vector<double> distance_mm;
  std::vector<double> exact;           // exact diffusion solution on the sphere
  std::vector<double> exact_error;     // bound-style estimate of |exact − true|
  std::vector<double> dipole;          // the paper's dipole on the sphere
  std::vector<double> planar_dipole;   // eq. (5) at ρ = geodesic distance
  std::vector<double> chord_dipole;    // eq. (5) at ρ = chord
  std::size_t terms = 0;               // series terms used (0 for the half-space)
  double truncation_bound = 0;         // mm^-2, bounds the truncation error everywhere
  double peak = 0;                     // exact at distance 0
  bool converged = true;
  std::string summed_on;               // where the series was summed (SeriesSummer)

  // exact is meaningful where it exceeds its error estimate.
  bool significant(std::size_t i) const { return exact[i] > exact_error[i]; }
};

// Validates every input (ParameterError names the first bad one).
Profile sphere_profile(const Medium& medium, double radius_mm,
                       const std::vector<double>& distances_mm,
                       const ProfileOptions& options = {});

// Several channels (RGB) at one radius and set of distances, the Legendre sums of all of
// them in one call to `summer` (the CPU when null).
class SeriesSummer;
std::vector<Profile> sphere_profiles(const std::vector<Medium>& channels, double radius_mm,
                                     const std::vector<double>& distances_mm,
                                     const ProfileOptions& options = {},
                                     SeriesSummer* summer = nullptr);

void validate_options(const ProfileOptions& options);

// Largest geodesic distance: π R0 (the double product, as validated) on a sphere,
// Domain::kHalfSpaceDistanceMax on the half-space.
double max_distance_mm(double radius_mm);

}  // namespace sss
