#include "shape_table.h"

#include <algorithm>
#include <cmath>

#include "lighting/distant_light.h"
#include "parameter_error.h"
#include "sphere_profile.h"

namespace sss {
namespace {

double luminance(const float* rgb) { return 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]; }

}  // namespace

ShapePencilTable make_shape_pencil_table(const std::vector<Medium>& rgb, const SphereModel& model,
                                         double max_distance_mm, double max_curvature_per_mm,
                                         std::size_t distances, std::size_t curvatures) {
  CurvatureTableSpec spec;
  spec.model = model;
  spec.distances = distances;
  spec.curvatures = curvatures;
  spec.max_distance_mm = max_distance_mm;
  spec.max_curvature_per_mm = max_curvature_per_mm;
  const CurvatureTable c = curvature_table(rgb, spec);
  ShapePencilTable t;
  t.distances = distances;
  t.curvatures = curvatures;
  t.max_distance_mm = max_distance_mm;
  t.max_curvature_per_mm = max_curvature_per_mm;
  ProfileOptions options;
  options.model = model;
  options.dipoles = false;
  const std::vector<Profile> plane = sphere_profiles(rgb, INFINITY, c.distance_mm, options);
  for (std::size_t i = 0; i < distances; ++i)
    for (std::size_t k = 0; k < 3; ++k) {
      const Profile& p = plane[rgb.size() == 3 ? k : 0];
      t.plane_rgb.push_back(p.significant(i) ? float(p.quantities.albedo * p.exact[i]) : 0.0f);
    }
  for (std::size_t j = 0; j < curvatures; ++j)
    for (std::size_t i = 0; i < distances; ++i)
      for (std::size_t k = 0; k < 3; ++k) t.correction_rgb.push_back(float(c.at(j, i, rgb.size() == 3 ? k : 0)));
  t.peak_luminance = luminance(t.plane_rgb.data());
  return t;
}

ShapeLitTable make_shape_lit_table(const std::vector<Medium>& rgb, const SphereModel& model,
                                   double max_curvature_per_mm, std::size_t angles,
                                   std::size_t curvatures) {
  double limit = INFINITY;
  for (const Medium& m : rgb) limit = std::min(limit, 1 / min_radius_mm(m));
  require_in_range("max-curvature", max_curvature_per_mm, 1e-6, limit, "mm^-1");
  ShapeLitTable t;
  t.angles = angles;
  t.curvatures = curvatures;
  t.max_curvature_per_mm = max_curvature_per_mm;
  std::vector<double> gamma;
  for (std::size_t i = 0; i < angles; ++i) gamma.push_back(180.0 * double(i) / double(angles - 1));
  LitOptions options;
  options.model = model;
  for (std::size_t j = 0; j < curvatures; ++j) {
    const double k = max_curvature_per_mm * double(j) / double(curvatures - 1);
    const std::vector<LitProfile> p = lit_profiles(rgb, k == 0 ? INFINITY : 1 / k, gamma, options);
    for (std::size_t i = 0; i < angles; ++i)
      for (std::size_t c = 0; c < 3; ++c) {
        const LitProfile& q = p[p.size() == 3 ? c : 0];
        t.rgb.push_back(q.significant(i) ? float(q.exact[i]) : 0.0f);
      }
  }
  for (std::size_t k = 0; k < t.rgb.size(); k += 3) t.peak_luminance = std::max(t.peak_luminance, luminance(&t.rgb[k]));
  return t;
}

ShapePencilTable ellipsoid_pencil_table(const std::vector<Medium>& rgb, const SphereModel& model,
                                        const Ellipsoid& e) {
  double shortest = INFINITY;
  for (double phi : {0.0, M_PI / 4, M_PI / 2}) shortest = std::min(shortest, section_arc_length(e, phi, M_PI / 2));
  return make_shape_pencil_table(rgb, model, std::min(shortest, 30.0), 1.02 * std::max(e.kappa1(), e.kappa2()));
}

ShapeLitTable ellipsoid_lit_table(const std::vector<Medium>& rgb, const SphereModel& model,
                                  const Ellipsoid& e) {
  const double kappa_max = std::max({e.a / (e.b * e.b), e.a / (e.c * e.c), e.b / (e.a * e.a),
                                     e.b / (e.c * e.c), e.c / (e.a * e.a), e.c / (e.b * e.b)});
  return make_shape_lit_table(rgb, model, 1.02 * kappa_max);
}

}  // namespace sss
