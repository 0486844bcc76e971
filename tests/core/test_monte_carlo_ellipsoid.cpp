// Photon transport in an ellipsoid (issue #23): the sphere as A = B = C against the sphere
// walk, the section arc length and patch areas against elliptic integrals (Boost.Math), and
// energy at sigma_a = 0.
#include <boost/math/special_functions/ellint_1.hpp>
#include <boost/math/special_functions/ellint_2.hpp>
#include <catch2/catch.hpp>
#include <cmath>

#include "monte_carlo.h"
#include "monte_carlo_ellipsoid.h"

using namespace sss;

TEST_CASE("Ellipsoid geometry: arc lengths and areas against elliptic integrals",
          "[mc][ellipsoid]") {
  // A prolate section: r = 12 along x, c = 5: s(t) = r E(t, k), k² = 1 − c²/r².
  const Ellipsoid e{12, 7, 5};
  const double k = std::sqrt(1 - 25.0 / 144);
  for (double t : {0.3, 1.0, 2.0, 3.0})
    CHECK(section_arc_length(e, 0, t) == Approx(12 * boost::math::ellint_2(k, t)).epsilon(1e-12));
  // The whole surface (s to beyond every section's end): Legendre's closed form,
  // S = 2πc² + 2πab/sin ψ (E(ψ, m) sin²ψ + F(ψ, m) cos²ψ), cos ψ = c/a,
  // m² = a²(b² − c²)/(b²(a² − c²)) for a ≥ b ≥ c.
  const double a = 12, b = 7, c = 5, psi = std::acos(c / a);
  const double m = std::sqrt(a * a * (b * b - c * c) / (b * b * (a * a - c * c)));
  const double total = 2 * M_PI * c * c +
                       2 * M_PI * a * b / std::sin(psi) *
                           (boost::math::ellint_2(m, psi) * std::sin(psi) * std::sin(psi) +
                            boost::math::ellint_1(m, psi) * std::cos(psi) * std::cos(psi));
  // 24 × 24 Gauss–Legendre over one patch: the integrand is smooth but the far pole's
  // t-range differs with φ; 1e-6 relative is what the tally needs (its errors are ~1e-3).
  CHECK(ellipsoid_patch_area(e, 0, 1e9, 0, M_PI / 2) == Approx(total).epsilon(1e-6));
  // On a sphere a patch is (φ1 − φ0)/(π/2) of a ring, 2π R² (cos(s0/R) − cos(s1/R)).
  const Ellipsoid sphere{10, 10, 10};
  CHECK(ellipsoid_patch_area(sphere, 2, 3, 0.1, 0.4) ==
        Approx(4 * 0.3 * 100 * (std::cos(0.2) - std::cos(0.3))).epsilon(1e-12));
}

TEST_CASE("Ellipsoid MC: A = B = C is the sphere within statistics, and energy at sigma_a = 0",
          "[mc][ellipsoid]") {
  McEllipsoidOptions o;
  o.walk.sigma_s_per_mm = 1;
  o.walk.sigma_a_per_mm = 0.01;
  o.walk.photons = 200000;
  o.shape = {8, 8, 8};
  for (int i = 0; i <= 6; ++i) o.walk.ring_edges_mm.push_back(i * 1.0);
  const McEllipsoidResult e = mc_ellipsoid_cpu(o);
  McOptions s = o.walk;
  s.radius_mm = 8;
  s.seed = 7;  // independent photons
  const McResult sphere = mc_estimate(s, mc_run_cpu(s));
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t r = 0; r < 6; ++r) {
      const McEstimate& a = e.exitance[k][r];
      const McEstimate& b = sphere.exitance[r];
      INFO("sector " << k << " ring " << r << ": " << a.value << " +- " << a.standard_error
                     << " against " << b.value << " +- " << b.standard_error);
      // 4 sigma of the two runs' batch errors together: one failure in ~16000 per ring.
      CHECK(std::fabs(a.value - b.value) < 4 * std::hypot(a.standard_error, b.standard_error));
    }
  o.walk.sigma_a_per_mm = 0;
  o.walk.photons = 20000;
  o.shape = {12, 7, 5};
  const McEllipsoidResult lossless = mc_ellipsoid_cpu(o);
  // Nothing absorbed: all the entering power leaves, T0 = 1 − ((η − 1)/(η + 1))².
  CHECK(lossless.reflected.value == Approx(entry_transmittance(1.3)).margin(4 * lossless.reflected.standard_error + 1e-12));
}

TEST_CASE("Ellipsoid MC under the distant light: A = B = C is the sphere within statistics",
          "[mc][ellipsoid]") {
  const Ellipsoid sphere{6, 6, 6};
  // By the Gauss map on a sphere: R² times the solid angle of the normals.
  CHECK(ellipsoid_normal_patch_area(sphere, 0.2, 0.5, 0.1, 0.3) ==
        Approx(4 * 36 * 0.2 * (std::cos(0.2) - std::cos(0.5))).epsilon(1e-12));
  double ks = 0, ka = 0;
  ellipsoid_curvatures_at_normal({12, 7, 5}, 0, 0, &ks, &ka);  // the pole: κ1 = c/a², κ2 = c/b²
  CHECK(ks == Approx(5.0 / 144));
  CHECK(ka == Approx(5.0 / 49));
  McEllipsoidOptions o;
  o.walk.sigma_s_per_mm = 1;
  o.walk.sigma_a_per_mm = 0.01;
  o.walk.photons = 200000;
  o.walk.light = McLight::directional;
  o.walk.ring_angles_deg = {20, 60, 90, 120};
  o.walk.ring_width_deg = 10;
  o.shape = sphere;
  o.sector_deg = {0, 90};
  const McEllipsoidResult e = mc_ellipsoid_cpu(o);
  McOptions s = o.walk;
  s.radius_mm = 6;
  s.seed = 5;
  const McResult rings = mc_estimate(s, mc_run_cpu(s));
  for (std::size_t k = 0; k < 2; ++k)
    for (std::size_t r = 0; r < 4; ++r) {
      const McEstimate& a = e.exitance[k][r];
      const McEstimate& b = rings.exitance[r];
      INFO("sector " << k << " ring " << r << ": " << a.value << " +- " << a.standard_error
                     << " against " << b.value << " +- " << b.standard_error);
      CHECK(std::fabs(a.value - b.value) < 4 * std::hypot(a.standard_error, b.standard_error));
    }
}
