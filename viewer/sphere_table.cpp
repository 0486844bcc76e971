#include "sphere_table.h"

#include <algorithm>
#include <cmath>

#include "parameter_error.h"

namespace sss {
namespace {

void require_finite_radius(double radius_mm) {
  if (!(radius_mm < INFINITY))
    throw ParameterError("radius", radius_mm, "finite, for a rendered sphere", "mm");
}

double luminance(const std::vector<float>& rgb3, std::size_t i) {
  return 0.2126 * rgb3[3 * i] + 0.7152 * rgb3[3 * i + 1] + 0.0722 * rgb3[3 * i + 2];
}

}  // namespace

std::size_t table_samples_for(double radius_px) {
  return std::clamp<std::size_t>(static_cast<std::size_t>(2 * radius_px) + 64, 128, 8192);
}

std::size_t zoomable_table_samples(const std::vector<Medium>& rgb, double radius_mm,
                                   double radius_px, double theta_max_rad) {
  // The pixel rule covers [0, π/2]; the same t spacing over a longer range needs
  // sqrt(θ_max/(π/2)) times the samples.
  const double span = std::sqrt(theta_max_rad / (0.5 * M_PI));
  double needed = span * static_cast<double>(table_samples_for(radius_px));
  for (const Medium& m : rgb)
    needed = std::max(needed, 1 + 25 * std::sqrt(theta_max_rad * radius_mm / derive(m).z0_mm));
  return static_cast<std::size_t>(std::clamp(std::ceil(needed), 128.0, 8192.0));
}

SphereTable make_sphere_table(const std::vector<Medium>& rgb, double radius_mm,
                              std::size_t samples, const ProfileOptions& options,
                              SeriesSummer* summer, double theta_max_rad) {
  require_finite_radius(radius_mm);
  if (!(theta_max_rad > 0 && theta_max_rad <= M_PI))
    throw ParameterError("theta_max", theta_max_rad, "(0, pi]", "rad");
  SphereTable table;
  table.samples = std::max<std::size_t>(samples, 2);
  table.theta_max_rad = theta_max_rad;
  std::vector<double> distances(table.samples);
  for (std::size_t i = 0; i < table.samples; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(table.samples - 1);
    distances[i] = radius_mm * theta_max_rad * t * t;
  }
  // The geodesic distance may not pass the antipode, π R0 as validated.
  if (theta_max_rad == M_PI) distances.back() = max_distance_mm(radius_mm);
  // The beam's profile (and single scattering) diverges where the ray enters and leaves,
  // s = 0 and s = π R0 (the core refuses both): the entry point's sample takes the value of the first positive
  // one, R0 θ_max/(N−1)², so the shader's lookup stays finite and the peak below is that
  // sample's; the antipode's, on a table over [0, π], that of the sample before it.
  if (diverges_at_ends(options.model)) {
    distances[0] = distances[1];
    if (theta_max_rad == M_PI) distances.back() = distances[table.samples - 2];
  }
  const std::vector<Profile> profiles = sphere_profiles(rgb, radius_mm, distances, options, summer);
  table.exact_rgb.resize(3 * table.samples);
  table.dipole_rgb.resize(3 * table.samples);
  for (std::size_t ch = 0; ch < profiles.size() && ch < 3; ++ch) {
    const Profile& p = profiles[ch];
    const double albedo = p.quantities.albedo;  // Jensen's R_d = α' R for colours
    table.terms = std::max(table.terms, p.terms);
    table.summed_on = p.summed_on;
    for (std::size_t i = 0; i < table.samples; ++i) {
      const bool resolved = p.significant(i);
      table.below_error += !resolved;
      table.exact_rgb[3 * i + ch] = resolved ? static_cast<float>(albedo * p.exact[i]) : 0.0f;
      table.dipole_rgb[3 * i + ch] = static_cast<float>(albedo * p.dipole[i]);
    }
  }
  table.peak_luminance = std::max(luminance(table.exact_rgb, 0), luminance(table.dipole_rgb, 0));
  return table;
}

double glow_half_angle_rad(const SphereTable& table, double fraction_of_peak) {
  const double floor = fraction_of_peak * table.peak_luminance;
  std::size_t last = 0;
  for (std::size_t i = 0; i < table.samples; ++i)
    if (luminance(table.exact_rgb, i) >= floor || luminance(table.dipole_rgb, i) >= floor) last = i;
  const double t = static_cast<double>(last) / static_cast<double>(std::max<std::size_t>(table.samples - 1, 1));
  return table.theta_max_rad * t * t;
}

LitTable make_lit_table(const std::vector<LitProfile>& channels) {
  LitTable table;
  if (channels.empty()) return table;
  table.angle_deg = channels[0].angle_deg;
  const std::size_t n = table.samples();
  table.exact_rgb.resize(3 * n);
  table.dipole_rgb.resize(3 * n);
  for (int ch = 0; ch < 3; ++ch) {
    const LitProfile& p = channels[channels.size() == 3 ? ch : 0];
    table.terms = std::max(table.terms, p.terms);
    for (std::size_t i = 0; i < n; ++i) {
      // As on the pencil table: an exact value not above its error bound is drawn black.
      const bool resolved = p.significant(i);
      if (channels.size() == 3 || ch == 0) table.below_error += !resolved;
      table.exact_rgb[3 * i + ch] = resolved ? static_cast<float>(p.exact[i]) : 0.0f;
      table.dipole_rgb[3 * i + ch] = static_cast<float>(p.dipole[i]);
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    table.peak_luminance = std::max({table.peak_luminance, luminance(table.exact_rgb, i),
                                     luminance(table.dipole_rgb, i)});
  return table;
}

LitTable make_lit_table(const std::vector<Medium>& rgb, double radius_mm,
                        const LitOptions& options, SeriesSummer* summer) {
  require_finite_radius(radius_mm);
  return make_lit_table(
      lit_profiles(rgb, radius_mm, lit_table_angles_deg(rgb, radius_mm), options, summer));
}

}  // namespace sss
