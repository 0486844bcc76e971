// The curvature correction table and its rules (issue #23).
#include <catch2/catch.hpp>
#include <cmath>

#include "materials.h"
#include "sphere/curvature_correction.h"
#include "sphere/first_order_curvature.h"
#include "sphere_profile.h"

using namespace sss;

TEST_CASE("Curvature rules: mean, Euler's directional curvature, concave refused", "[curvature]") {
  CHECK(rule_curvature(CurvatureRule::mean, 0.1, 0.3, 1.0) == Approx(0.2));
  CHECK(rule_curvature(CurvatureRule::directional, 0.1, 0.3, 0.0) == Approx(0.1));
  CHECK(rule_curvature(CurvatureRule::directional, 0.1, 0.3, M_PI / 2) == Approx(0.3));
  CHECK(rule_curvature(CurvatureRule::directional, 0.1, 0.3, M_PI / 4) == Approx(0.2));
  CHECK_THROWS_WITH(rule_curvature(CurvatureRule::directional, 0.1, -0.3, M_PI / 2),
                    Catch::Contains("concave point"));
}

TEST_CASE("Curvature table: C = 1 at kappa = 0, the sphere over the plane elsewhere",
          "[curvature]") {
  const Material* skin = find_material("Skin1");
  const std::vector<Medium> rgb = {skin->channel(0), skin->channel(1), skin->channel(2)};
  CurvatureTableSpec spec;
  spec.distances = 8;
  spec.curvatures = 5;
  spec.max_distance_mm = 40;  // past the antipode of the most curved rows (π/0.2 = 15.7 mm)
  const CurvatureTable t = curvature_table(rgb, spec);
  for (std::size_t i = 0; i < 8; ++i)
    for (std::size_t c = 0; c < 3; ++c) CHECK(t.at(0, i, c) == 1.0);
  const double k = t.curvature_per_mm[2];  // 0.1 mm^-1
  std::vector<double> s;
  for (double d : t.distance_mm)
    if (d < M_PI / k) s.push_back(d);
  const std::vector<Profile> sphere = sphere_profiles(rgb, 1 / k, s);
  const std::vector<Profile> plane = sphere_profiles(rgb, INFINITY, t.distance_mm);
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t c = 0; c < 3; ++c) {
      INFO("s = " << s[i] << " channel " << c);
      if (!sphere[c].significant(i)) continue;
      // The same profiles (dipoles or not, the exact column is the same series).
      CHECK(t.at(2, i, c) == Approx(sphere[c].exact[i] / plane[c].exact[i]).epsilon(1e-12));
    }
  // Beyond the antipode there is no exit point: written as 0 and counted.
  CHECK(t.at(4, 7, 0) == 0.0);
  CHECK(t.undefined > 0);
  spec.max_curvature_per_mm = 10;
  CHECK_THROWS_WITH(curvature_table(rgb, spec), Catch::Contains("max-curvature = 10"));
}

TEST_CASE("First order in curvature: the mean part is the sphere series' 1/R0 term",
          "[curvature][first-order]") {
  // Two independent routes to dJ/dH at H = 0: the perturbation of the planar dipole under a
  // displaced boundary (a real-space Poisson integral), and the exact sphere series at
  // R0 = 2000 and 4000 mm, Richardson-extrapolated ((J − J0) R0 = A + O(1/R0)).
  for (const Medium m : {Medium{1, 0.01, 1.3}, Medium{0.74, 0.032, 1.3}}) {
    const std::vector<double> s = {0.5, 2, 6};
    const FirstOrderCurvature fo = first_order_curvature(m, s);
    const Profile plane = sphere_profile(m, INFINITY, s);
    const Profile near = sphere_profile(m, 2000, s), far = sphere_profile(m, 4000, s);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double a = 2 * (far.exact[i] - plane.exact[i]) * 4000 - (near.exact[i] - plane.exact[i]) * 2000;
      INFO("sigma_s' " << m.sigma_s_per_mm << " s = " << s[i] << ": " << fo.mean[i] << " against " << a);
      CHECK(fo.plane[i] == Approx(plane.exact[i]).epsilon(1e-12));  // the planar dipole itself
      // The series' rounding at R0 = 4000 mm (~1e-13 of J0, times R0) and the O(1/R0²) left
      // after Richardson (~(A/R0)² R0/J0): 1e-4 of A.
      CHECK(fo.mean[i] == Approx(a).epsilon(1e-4));
    }
    // B is the same Poisson integral with the weight cos 2φ' (no second reference here: A's
    // agreement checks the kernel and the quadrature both share). B ≠ A in general: the
    // directional rule (B = A) is not the first-order solution.
    for (std::size_t i = 0; i < s.size(); ++i) CHECK(std::isfinite(fo.deviator[i]));
  }
}
