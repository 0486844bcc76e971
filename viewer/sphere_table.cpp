#include "sphere_table.h"

#include <algorithm>
#include <cmath>

#include "parameter_error.h"

namespace sss {

std::size_t table_samples_for(double radius_px) {
  return std::clamp<std::size_t>(static_cast<std::size_t>(2 * radius_px) + 64, 128, 8192);
}

SphereTable make_sphere_table(const std::vector<Medium>& rgb, double radius_mm,
                              std::size_t samples, const ProfileOptions& options,
                              SeriesSummer* summer) {
  if (!(radius_mm < INFINITY))
    throw ParameterError("radius", radius_mm, "finite, for a rendered sphere", "mm");
  SphereTable table;
  table.samples = std::max<std::size_t>(samples, 2);
  std::vector<double> distances(table.samples);
  for (std::size_t i = 0; i < table.samples; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(table.samples - 1);
    distances[i] = radius_mm * (0.5 * M_PI) * t * t;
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
  auto luminance = [](const std::vector<float>& rgb3, std::size_t i) {
    return 0.2126 * rgb3[3 * i] + 0.7152 * rgb3[3 * i + 1] + 0.0722 * rgb3[3 * i + 2];
  };
  table.peak_luminance = std::max(luminance(table.exact_rgb, 0), luminance(table.dipole_rgb, 0));
  return table;
}

}  // namespace sss
