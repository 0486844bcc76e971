// (b) The checks of PHYSICS.md §4 that any correct implementation passes.
#include <boost/math/quadrature/gauss.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "sphere_profile.h"
#include "sphere_series.h"
#include "closed_forms.h"
#include "tolerances.h"

using namespace sss;

namespace {


// 2π R0 ∫_0^{πR0} R(s) sin(s/R0) ds by 20-point Gauss–Legendre on panels growing by
// `grading` from z0/100, so the peak at the entry point is resolved.
double flux_by_quadrature(const Medium& medium, double radius, double grading) {
  using Rule = boost::math::quadrature::gauss<double, 20>;
  const double z0 = derive(medium).z0_mm, end = max_distance_mm(radius);
  std::vector<double> nodes, weights;
  double a = 0, width = z0 / 100;
  while (a < end) {
    const double b = std::min(end, a + width);
    const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
    const auto& x = Rule::abscissa();
    const auto& w = Rule::weights();
    for (std::size_t i = 0; i < x.size(); ++i) {
      for (int sign : {-1, 1}) {
        if (x[i] == 0 && sign < 0) continue;
        nodes.push_back(mid + sign * half * x[i]);
        weights.push_back(half * w[i]);
      }
    }
    a = b;
    width *= grading;
  }
  const Profile p = sphere_profile(medium, radius, nodes);
  double flux = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    flux += weights[i] * p.exact[i] * std::sin(nodes[i] / radius);
  return 2 * M_PI * radius * flux;
}

double max_relative_difference(const Profile& a, const Profile& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.exact.size(); ++i)
    if (b.significant(i)) worst = std::max(worst, std::abs(a.exact[i] / b.exact[i] - 1));
  return worst;
}

std::vector<double> spread_distances(double radius, std::size_t n) {
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i)
    s[i] = max_distance_mm(radius) * std::pow(double(i) / (n - 1), 2);
  return s;
}

}  // namespace

TEST_CASE("flux through the sphere equals the closed form (§4.1)", "[core][sphere][physics]") {
  struct Case { Medium medium; double radius; };
  const Case cases[] = {{{1.0, 0.01, 1.3}, 10.0},  {{1.0, 0.01, 1.3}, 100.0},
                        {{1.0, 0.0, 1.3}, 10.0},   {{1.0, 0.0, 1.3}, 300.0},
                        {{0.5, 5.0, 1.3}, 10.0},   {{1.0, 0.01, 2.0}, 10.0},
                        {{1.0, 0.01, 1.0}, 10.0},  {{0.99, 0.01, 1.3}, 1.01},
                        {{0.74, 0.032, 1.3}, 3.0}};
  for (const Case& c : cases) {
    const double expected = static_cast<double>(test::closed_form_flux(c.medium, c.radius));
    const double computed = flux_by_quadrature(c.medium, c.radius, 1.25);
    const double finer = flux_by_quadrature(c.medium, c.radius, 1.12);
    INFO(to_string(c.medium) << ", R0 = " << c.radius << ": flux " << computed
                             << " (finer panels " << finer << ") vs closed form " << expected);
    // The quadrature is converged far below the tolerance: finer panels agree to 1e-13.
    CHECK(std::abs(finer / computed - 1) < 1e-13);
    CHECK(std::abs(computed / expected - 1) < test::kFluxRelative);
    if (c.medium.sigma_a_per_mm == 0) CHECK(std::abs(computed - 1) < test::kFluxRelative);
  }
}

TEST_CASE("sigma_a = 0 gives the Kelvin image coefficients (§4.2)", "[core][sphere][physics]") {
  for (double radius : {1.5, 10.0, 1e4}) {
    const MediumQuantities q = derive({1.0, 0.0, 1.3});
    const SphereGeometry g = sphere_geometry(q, radius);
    const SeriesCoefficients series =
        sphere_series_coefficients(q, g, 1e-30, std::size_t{1} << 22);
    REQUIRE(series.converged);
    const long double r0 = g.radius_mm, rs = r0 - q.z0_mm, rb = r0 + q.zb_mm;
    double worst = 0;  // in units of the per-order tolerance
    CHECK(series.c[0] == 0.0);
    for (std::size_t m = 1; m < series.c.size(); ++m) {
      // c_m = m r'^m R0^{m−1}/R^{2m+1}
      const long double kelvin =
          m * std::pow(rs / rb, (long double)m) * std::pow(r0 / rb, (long double)m - 1) / (rb * rb);
      if (kelvin < 1e-300L) break;
      worst = std::max(worst, static_cast<double>(std::fabs(series.c[m] / kelvin - 1)) /
                                  test::kelvin_relative(m));
    }
    INFO("R0 = " << radius << ", terms " << series.c.size()
                 << ", worst error / tolerance " << worst);
    CHECK(worst <= 1.0);
  }
}

TEST_CASE("small sigma_a approaches sigma_a = 0 continuously (§4.2)", "[core][sphere][physics]") {
  const double radius = 10.0;
  const auto s = spread_distances(radius, 64);
  const Profile zero = sphere_profile({1.0, 0.0, 1.3}, radius, s);
  std::vector<double> gaps;
  for (double sigma_a : {1e-3, 1e-6, 1e-9}) {
    gaps.push_back(max_relative_difference(sphere_profile({1.0, sigma_a, 1.3}, radius, s), zero));
    INFO("sigma_a = " << sigma_a << ": max relative gap to sigma_a = 0 is " << gaps.back());
  }
  // kR0 ≪ 1 here and the leading dependence on σa is linear (the O(k) parts of
  // (k + 1/d)e^{−kd} cancel): a thousandfold smaller σa gives a thousandfold smaller gap.
  for (std::size_t i = 1; i < gaps.size(); ++i) {
    INFO("gap " << gaps[i - 1] << " -> " << gaps[i]);
    CHECK(gaps[i - 1] / gaps[i] == Approx(1000).epsilon(0.3));
  }
}

TEST_CASE("the exact curve tends to the planar dipole as R0 grows (§4.3)",
          "[core][sphere][physics]") {
  const Medium m{1.0, 0.01, 1.3};
  const std::vector<double> s = {2.0};
  std::vector<double> gaps;
  for (double radius : {10.0, 100.0, 1000.0, 10000.0}) {
    const Profile p = sphere_profile(m, radius, s);
    gaps.push_back(p.exact[0] / p.planar_dipole[0] - 1);
  }
  // PHYSICS.md §4.3: the ratio at s = 2 mm is about 1.23, 1.02, 1.002 for R0 = 10, 100, 1000.
  CHECK(gaps[0] == Approx(0.23).margin(0.01));
  CHECK(gaps[1] == Approx(0.02).margin(0.003));
  CHECK(gaps[2] == Approx(0.002).margin(0.0003));
  for (std::size_t i = 1; i < gaps.size(); ++i) {
    INFO("gap " << gaps[i - 1] << " -> " << gaps[i]);
    CHECK(gaps[i] > 0);
    CHECK(gaps[i - 1] / gaps[i] == Approx(10).margin(2.5));  // like 1/R0
  }
}

TEST_CASE("R(theta) is positive wherever it is resolved (§4.4)", "[core][sphere][physics]") {
  struct Case { Medium medium; double radius; };
  const Case cases[] = {{{1.0, 0.01, 1.3}, 10.0}, {{1.0, 0.0, 1.3}, 1e4},
                        {{0.5, 5.0, 1.3}, 10.0},  {{0.01, 10.0, 1.3}, 1.0},
                        {{100, 0.0, 1.0}, 5.0},   {{0.01, 0.0, 2.0}, 1e4}};
  for (const Case& c : cases) {
    const Profile p = sphere_profile(c.medium, c.radius, spread_distances(c.radius, 200));
    INFO(to_string(c.medium) << ", R0 = " << c.radius);
    for (std::size_t i = 0; i < p.exact.size(); ++i) {
      REQUIRE(std::isfinite(p.exact[i]));
      REQUIRE(std::isfinite(p.exact_error[i]));
      CHECK(p.exact[i] > -p.exact_error[i]);
      if (p.significant(i)) CHECK(p.exact[i] > 0);
    }
    CHECK(p.significant(0));
  }
}

TEST_CASE("the half-space radius gives the planar dipole as the exact solution",
          "[core][sphere]") {
  const Profile p = sphere_profile({1.0, 0.01, 1.3}, INFINITY, {0.0, 1.0, 100.0});
  CHECK(p.terms == 0);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(p.exact[i] == p.planar_dipole[i]);
    CHECK(p.dipole[i] == p.planar_dipole[i]);
  }
}
