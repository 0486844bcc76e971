#include "sphere_profile.h"

#include <cfloat>
#include <cmath>

#include "dipole.h"
#include "geometry.h"
#include "legendre_sum.h"
#include "series_summer.h"
#include "parameter_error.h"
#include "sphere_series.h"
#include "numerics/parallel_for.h"
#include "sphere/model_series.h"
#include "sphere/planar_models.h"
#include "sphere/single_scattering.h"

namespace sss {
namespace {

constexpr double kInv4Pi = 0.07957747154594766788;
constexpr double kEps = DBL_EPSILON;

// Rounding of the closed-form free term (sqrt, exp and a few products), in units of ε.
// The series' share comes from the summer (legendre_sum.h's model on the CPU); the
// coefficients carry long-double accuracy, so their one rounding to double is inside it.
constexpr double kFreeTermRoundings = 16;
// Relative target of the beams' depth integrals and of the flat limits' quadratures.
constexpr double kQuadratureTolerance = 1e-12;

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

void fill_half_space(SphereModel model, Profile& p) {
  model.single_scattering = false;  // added after (add_single_scattering)
  if (model == SphereModel{}) {
    // The planar dipole is the exact solution of the flat problem (PHYSICS.md §2).
    p.exact = p.planar_dipole;
    p.exact_error.resize(p.exact.size());
    for (std::size_t i = 0; i < p.exact.size(); ++i)
      p.exact_error[i] = kFreeTermRoundings * kEps * p.exact[i];
    p.peak = planar_dipole(p.quantities, 0.0);
    p.summed_on = "closed form (half-space)";
    return;
  }
  // The other models' flat limits are one-dimensional integrals (sphere/planar_models.h).
  const std::size_t n = p.distance_mm.size();
  p.exact.resize(n);
  p.exact_error.resize(n);
  parallel_for(n, [&](std::size_t i) {
    const FreeTermValue v = planar_model(p.quantities, model, p.distance_mm[i], kQuadratureTolerance);
    p.exact[i] = v.value;
    p.exact_error[i] = v.error;
  });
  if (model.source == SourceModel::beam) {  // diverges at ρ = 0: the largest value computed
    p.peak = 0;
    for (double v : p.exact) p.peak = std::max(p.peak, v);
  } else {
    p.peak = planar_model(p.quantities, model, 0.0, kQuadratureTolerance).value;
  }
  p.summed_on = "adaptive quadrature (half-space)";
}

// The surface points of the distances, split by side: θ ≤ π/2 sums in u = 1 − cos θ,
// θ > π/2 in u = 1 + cos θ with alternating coefficients, so each side keeps its digits
// near its pole.
struct SampleSplit {
  std::vector<SurfacePoint> points;
  std::vector<std::size_t> near_index, far_index;
};

SampleSplit split_samples(const std::vector<double>& distances, double radius_mm,
                          SeriesSumRequest& request) {
  SampleSplit split;
  for (std::size_t i = 0; i < distances.size(); ++i) {
    const SurfacePoint sp = surface_point(distances[i], radius_mm);
    split.points.push_back(sp);
    if (sp.sin2_half <= 0.5) {
      request.u_near.push_back(2.0 * sp.sin2_half);
      split.near_index.push_back(i);
    } else {
      request.u_far.push_back(2.0 * sp.cos2_half);
      split.far_index.push_back(i);
    }
  }
  return split;
}

void fill_spheres(const ProfileOptions& options, SeriesSummer& summer,
                  std::vector<Profile>& profiles) {
  const double radius = profiles[0].radius_mm;
  std::vector<SeriesCoefficients> series;
  std::vector<SphereGeometry> geometry;
  std::vector<double> free_at_entry;
  const bool robin = options.model.boundary == BoundaryModel::robin;
  // The paper's free term and coefficients, or the robin boundary's (sphere/model_series.h).
  auto free_term = [&](std::size_t ch, const SurfacePoint& sp) {
    return point_free_term(profiles[ch].quantities, geometry[ch], options.model.boundary, sp);
  };
  for (Profile& p : profiles) {
    geometry.push_back(sphere_geometry(p.quantities, radius));
    free_at_entry.push_back(free_term(geometry.size() - 1, surface_point(0.0, radius)));
    const double tol = options.tolerance * free_at_entry.back();
    // The paper's series, or the surface factors' (robin; the flux-and-fluence exitance).
    series.push_back(robin || p.quantities.c_phi != 0
                         ? point_surface_coefficients(p.quantities, radius, options.model.boundary,
                                                      tol, options.max_terms, options.cancel)
                         : sphere_series_coefficients(p.quantities, geometry.back(), tol,
                                                      options.max_terms, options.cancel));
  }
  SeriesSumRequest request;
  for (std::size_t ch = 0; ch < series.size(); ++ch) {
    request.channels.push_back(&series[ch]);
    request.scale.push_back(free_at_entry[ch] + series[ch].sum);
  }
  const SampleSplit split = split_samples(profiles[0].distance_mm, radius, request);
  if (options.cancel && options.cancel->load()) throw Cancelled();
  const SeriesSumResult sums = summer.sum(request);
  if (options.cancel && options.cancel->load()) throw Cancelled();

  for (std::size_t ch = 0; ch < profiles.size(); ++ch) {
    Profile& p = profiles[ch];
    const SeriesCoefficients& c = series[ch];
    p.terms = c.c.size();
    p.converged = c.converged;
    p.truncation_bound = kInv4Pi * c.tail_bound;
    p.peak = kInv4Pi * (free_at_entry[ch] + c.sum);
    p.summed_on = summer.describe();
    const std::size_t n = p.distance_mm.size();
    p.exact.resize(n);
    p.exact_error.resize(n);
    auto finish = [&](std::size_t i, double series_value) {
      const double free = free_term(ch, split.points[i]);
      p.exact[i] = kInv4Pi * (free + series_value);
      p.exact_error[i] = kInv4Pi * (c.tail_bound + sums.rounding_bound[ch] +
                                    kFreeTermRoundings * kEps * free);
    };
    for (std::size_t j = 0; j < split.near_index.size(); ++j)
      finish(split.near_index[j], sums.near[ch][j]);
    for (std::size_t j = 0; j < split.far_index.size(); ++j)
      finish(split.far_index[j], sums.far[ch][j]);
  }
}

// The beam of sources: per-sample depth integrals of the free term, the series of
// depth-integrated coefficients (sphere/model_series.h), summed once for all samples.
void fill_beams(const ProfileOptions& options, SeriesSummer& summer,
                std::vector<Profile>& profiles) {
  const double radius = profiles[0].radius_mm;
  const BoundaryModel boundary = options.model.boundary;
  const double tolerance = boundary == BoundaryModel::robin
                               ? std::max(options.tolerance, kBeamToleranceFloor)
                               : options.tolerance;
  double theta_min = M_PI;
  for (double s : profiles[0].distance_mm) theta_min = std::min(theta_min, s / radius);
  std::vector<BeamSeries> series;
  std::vector<double> scale;
  for (Profile& p : profiles) {
    // The scale of the truncation target: the free term one transport length from entry.
    const SurfacePoint ref = surface_point(std::min(p.quantities.z0_mm, 0.5 * M_PI * radius), radius);
    scale.push_back(beam_free_term(p.quantities, radius, boundary, ref, kQuadratureTolerance).value);
    series.push_back(beam_series(p.quantities, radius, boundary, tolerance * scale.back(),
                                 theta_min, options.max_terms, options.cancel));
  }
  SeriesSumRequest request;
  for (std::size_t ch = 0; ch < series.size(); ++ch) {
    request.channels.push_back(&series[ch].c);
    request.scale.push_back(scale[ch]);
  }
  const SampleSplit split = split_samples(profiles[0].distance_mm, radius, request);
  if (options.cancel && options.cancel->load()) throw Cancelled();
  const SeriesSumResult sums = summer.sum(request);
  const std::size_t n = profiles[0].distance_mm.size();
  std::vector<std::vector<FreeTermValue>> free(profiles.size());
  parallel_for(profiles.size(), [&](std::size_t ch) {
    free[ch] = beam_free_terms(profiles[ch].quantities, radius, boundary, split.points,
                               kBeamFreeTolerance);
  }, options.cancel);
  for (std::size_t ch = 0; ch < profiles.size(); ++ch) {
    Profile& p = profiles[ch];
    const BeamSeries& b = series[ch];
    p.terms = b.c.c.size();
    p.converged = b.c.converged;
    p.truncation_bound = kInv4Pi * b.tail_at(surface_point(theta_min * radius, radius));
    p.summed_on = summer.describe();
    p.exact.resize(n);
    p.exact_error.resize(n);
    auto finish = [&](std::size_t i, double series_value) {
      const SurfacePoint& sp = split.points[i];
      double closed_rounding = 0;
      const double closed = b.closed_form_at(sp, &closed_rounding);
      p.exact[i] = kInv4Pi * (free[ch][i].value + closed + series_value);
      p.exact_error[i] =
          kInv4Pi * (free[ch][i].error + b.tail_at(sp) + sums.rounding_bound[ch] +
                     closed_rounding + kFreeTermRoundings * kEps * free[ch][i].value);
    };
    for (std::size_t j = 0; j < split.near_index.size(); ++j)
      finish(split.near_index[j], sums.near[ch][j]);
    for (std::size_t j = 0; j < split.far_index.size(); ++j)
      finish(split.far_index[j], sums.far[ch][j]);
    p.peak = 0;  // the beam's profile diverges at s = 0: the largest value computed
    for (double v : p.exact) p.peak = std::max(p.peak, v);
  }
}

// The single-scattering term (sphere/single_scattering.h) added to the exact column, per
// unit α' like the column: value/α'. Its profile diverges at s = 0 like the beam's, so the
// peak becomes the largest value computed.
void add_single_scattering(const std::vector<Medium>& channels, std::vector<Profile>& profiles,
                           const std::atomic<bool>* cancel) {
  for (std::size_t ch = 0; ch < profiles.size(); ++ch) {
    Profile& p = profiles[ch];
    const double per_alpha = 1 / p.quantities.albedo;
    parallel_for(p.distance_mm.size(), [&](std::size_t i) {
      const SingleScatteringValue v = pencil_single_scattering(
          channels[ch], p.radius_mm, p.distance_mm[i], kSingleScatteringTolerance);
      p.exact[i] += per_alpha * v.value;
      p.exact_error[i] += per_alpha * v.error;
    }, cancel);
    for (double v : p.exact) p.peak = std::max(p.peak, v);
  }
}

}  // namespace

double max_distance_mm(double radius_mm) {
  return std::isinf(radius_mm) ? Domain::kHalfSpaceDistanceMax : M_PI * radius_mm;
}

void validate_options(const ProfileOptions& options) {
  require_in_range("tolerance", options.tolerance, 1e-16, 1e-2, "");
}

std::vector<Profile> sphere_profiles(const std::vector<Medium>& channels, double radius_mm,
                                     const std::vector<double>& distances_mm,
                                     const ProfileOptions& options, SeriesSummer* summer) {
  std::vector<Profile> profiles(channels.size());
  for (std::size_t ch = 0; ch < channels.size(); ++ch) {
    // The exact model's quantities (its diffusion coefficient); the dipoles keep [JMLH01]'s.
    profiles[ch].quantities = model_quantities(channels[ch], options.model);
    validate_radius(channels[ch], radius_mm);
  }
  validate_options(options);
  const double max_distance = max_distance_mm(radius_mm);
  if (diverges_at_ends(options.model)) {
    // The beam's sources touch the surface at entry (and at the far pole), and single
    // scattering happens along the beam: the profile diverges there, so s = 0 and s = πR0
    // are refused.
    const char* what = diverging_term(options.model);
    for (double s : distances_mm)
      if (!(s > 0 && s < max_distance))
        throw ParameterError("distance", s,
                             "(0, " + format_number(max_distance) + ") mm for " + what +
                                 ", whose profile diverges where the beam enters and leaves",
                             "mm");
  }
  for (double s : distances_mm) require_in_range("distance", s, 0.0, max_distance, "mm");
  for (Profile& p : profiles) {
    p.radius_mm = radius_mm;
    p.distance_mm = distances_mm;
  }
  for (std::size_t ch = 0; ch < profiles.size(); ++ch) {
    Profile& p = profiles[ch];
    if (options.dipoles || std::isinf(radius_mm)) fill_dipoles(derive(channels[ch]), radius_mm, p);
    if (std::isinf(radius_mm)) fill_half_space(options.model, p);
  }
  if (profiles.empty()) return profiles;
  if (!std::isinf(radius_mm)) {
    CpuSeriesSummer cpu;
    if (options.model.source == SourceModel::beam)
      fill_beams(options, summer ? *summer : cpu, profiles);
    else
      fill_spheres(options, summer ? *summer : cpu, profiles);
  }
  if (options.model.single_scattering) add_single_scattering(channels, profiles, options.cancel);
  return profiles;
}

Profile sphere_profile(const Medium& medium, double radius_mm,
                       const std::vector<double>& distances_mm,
                       const ProfileOptions& options) {
  return sphere_profiles({medium}, radius_mm, distances_mm, options).front();
}

}  // namespace sss
