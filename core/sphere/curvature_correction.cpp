#include "sphere/curvature_correction.h"

#include <cmath>

#include "parameter_error.h"
#include "sphere_profile.h"

namespace sss {

const char* curvature_rule_name(CurvatureRule r) {
  return r == CurvatureRule::mean ? "mean" : "directional";
}

double rule_curvature(CurvatureRule rule, double k1, double k2, double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  const double k = rule == CurvatureRule::mean ? 0.5 * (k1 + k2) : k1 * c * c + k2 * s * s;
  if (!(k >= 0))
    throw ParameterError("curvature", k, "[0, inf) mm^-1: a concave point (a cavity) is another "
                                         "boundary-value problem, not covered by the sphere", "mm^-1");
  return k;
}

CurvatureTable curvature_table(const std::vector<Medium>& channels, const CurvatureTableSpec& spec) {
  for (const Medium& m : channels) validate(m);
  for (auto [name, n] : {std::pair<const char*, std::size_t>{"distances", spec.distances},
                         {"curvatures", spec.curvatures}})
    if (n < 2 || n > 4096) throw ParameterError(name, double(n), "[2, 4096]", "");
  require_in_range("max-distance", spec.max_distance_mm, 1e-3, 1e3, "mm");
  double limit = INFINITY;
  for (const Medium& m : channels) limit = std::min(limit, 1 / min_radius_mm(m));
  require_in_range("max-curvature", spec.max_curvature_per_mm, 1e-6, limit, "mm^-1");
  CurvatureTable t;
  t.spec = spec;
  t.channels = channels;
  for (std::size_t i = 0; i < spec.distances; ++i)
    t.distance_mm.push_back((i + 0.5) * spec.max_distance_mm / double(spec.distances));
  for (std::size_t j = 0; j < spec.curvatures; ++j)
    t.curvature_per_mm.push_back(spec.max_curvature_per_mm * double(j) / double(spec.curvatures - 1));
  ProfileOptions options;
  options.model = spec.model;
  options.dipoles = false;
  const std::size_t nc = channels.size(), n = spec.distances;
  t.value.assign(spec.curvatures * n * nc, 0.0);
  const std::vector<Profile> plane = sphere_profiles(channels, INFINITY, t.distance_mm, options);
  for (std::size_t j = 0; j < spec.curvatures; ++j) {
    const double k = t.curvature_per_mm[j];
    std::vector<double> s;  // the distances that exist on this sphere
    for (double d : t.distance_mm)
      if (k == 0 || d < M_PI / k) s.push_back(d);
    const std::vector<Profile> sphere =
        k == 0 || s.empty() ? plane : sphere_profiles(channels, 1 / k, s, options);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t c = 0; c < nc; ++c) {
        double& v = t.value[(j * n + i) * nc + c];
        if (i >= (k == 0 ? n : s.size()) || !sphere[c].significant(i) || !plane[c].significant(i)) {
          ++t.undefined;
          continue;
        }
        v = k == 0 ? 1.0 : sphere[c].exact[i] / plane[c].exact[i];
      }
  }
  return t;
}

}  // namespace sss
