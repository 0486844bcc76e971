#include "sphere_profile.h"

#include <cfloat>
#include <cmath>

#include "dipole.h"
#include "geometry.h"
#include "legendre_sum.h"
#include "parameter_error.h"
#include "sphere_series.h"

namespace sss {
namespace {

constexpr double kInv4Pi = 0.07957747154594766788;
constexpr double kEps = DBL_EPSILON;

// Rounding of the closed-form free term (sqrt, exp and a few products), in units of ε.
// The series' share is legendre_sum.h's model; its coefficients carry long-double
// accuracy, so their one rounding to double is inside kRoundingsPerTerm.
constexpr double kFreeTermRoundings = 16;

void fill_dipoles(const MediumQuantities& q, double radius_mm, Profile& p) {
  const std::size_t n = p.distance_mm.size();
  p.dipole.resize(n);
  p.planar_dipole.resize(n);
  p.chord_dipole.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.planar_dipole[i] = planar_dipole(q, p.distance_mm[i]);
    if (std::isinf(radius_mm)) {
      p.dipole[i] = p.chord_dipole[i] = p.planar_dipole[i];
    } else {
      const SurfacePoint sp = surface_point(p.distance_mm[i], radius_mm);
      p.dipole[i] = sphere_dipole(q, radius_mm, sp);
      p.chord_dipole[i] = chord_dipole(q, radius_mm, sp);
    }
  }
}

void fill_half_space(Profile& p) {
  // The planar dipole is the exact solution of the flat problem (PHYSICS.md §2).
  p.exact = p.planar_dipole;
  p.exact_error.resize(p.exact.size());
  for (std::size_t i = 0; i < p.exact.size(); ++i)
    p.exact_error[i] = kFreeTermRoundings * kEps * p.exact[i];
  p.peak = planar_dipole(p.quantities, 0.0);
}

void fill_sphere(const ProfileOptions& options, Profile& p) {
  const MediumQuantities& q = p.quantities;
  const SphereGeometry g = sphere_geometry(q, p.radius_mm);
  const double free_at_entry = free_space_term(q, g, surface_point(0.0, p.radius_mm));
  const SeriesCoefficients series = sphere_series_coefficients(
      q, g, options.tolerance * free_at_entry, options.max_terms);
  p.terms = series.c.size();
  p.converged = series.converged;
  p.truncation_bound = kInv4Pi * series.tail_bound;
  p.peak = kInv4Pi * (free_at_entry + series.sum);

  // Split the samples: θ ≤ π/2 sums in u = 1 − cos θ, θ > π/2 in u = 1 + cos θ with the
  // alternating coefficients, so each side keeps its digits near its pole.
  const std::size_t n = p.distance_mm.size();
  std::vector<SurfacePoint> points(n);
  std::vector<double> u_near, u_far, s_near, s_far;
  std::vector<std::size_t> near_index, far_index;
  for (std::size_t i = 0; i < n; ++i) {
    points[i] = surface_point(p.distance_mm[i], p.radius_mm);
    if (points[i].sin2_half <= 0.5) {
      u_near.push_back(2.0 * points[i].sin2_half);
      near_index.push_back(i);
    } else {
      u_far.push_back(2.0 * points[i].cos2_half);
      far_index.push_back(i);
    }
  }
  s_near.resize(u_near.size());
  s_far.resize(u_far.size());
  legendre_series(series.c.data(), series.c.size(), u_near.data(), s_near.data(),
                  u_near.size());
  legendre_series(series.c.data(), series.c.size(), u_far.data(), s_far.data(),
                  u_far.size(), /*alternate=*/true);
  p.exact.resize(n);
  p.exact_error.resize(n);
  const double series_rounding =
      kEps * (kRoundingsPerTerm * series.sum + kRoundingsPerOrder * series.order_weighted_sum);
  auto finish = [&](std::size_t i, double series_value) {
    const double free = free_space_term(q, g, points[i]);
    p.exact[i] = kInv4Pi * (free + series_value);
    p.exact_error[i] =
        kInv4Pi * (series.tail_bound + series_rounding + kFreeTermRoundings * kEps * free);
  };
  for (std::size_t j = 0; j < near_index.size(); ++j) finish(near_index[j], s_near[j]);
  for (std::size_t j = 0; j < far_index.size(); ++j) finish(far_index[j], s_far[j]);
}

}  // namespace

double max_distance_mm(double radius_mm) {
  return std::isinf(radius_mm) ? Domain::kHalfSpaceDistanceMax : M_PI * radius_mm;
}

void validate_options(const ProfileOptions& options) {
  require_in_range("tolerance", options.tolerance, 1e-16, 1e-2, "");
}

Profile sphere_profile(const Medium& medium, double radius_mm,
                       const std::vector<double>& distances_mm,
                       const ProfileOptions& options) {
  Profile p;
  p.quantities = derive(medium);
  validate_radius(medium, radius_mm);
  validate_options(options);
  const double max_distance = max_distance_mm(radius_mm);
  for (double s : distances_mm) require_in_range("distance", s, 0.0, max_distance, "mm");
  p.radius_mm = radius_mm;
  p.distance_mm = distances_mm;
  fill_dipoles(p.quantities, radius_mm, p);
  if (std::isinf(radius_mm)) {
    fill_half_space(p);
  } else {
    fill_sphere(options, p);
  }
  return p;
}

}  // namespace sss
