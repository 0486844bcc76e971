// The truncation bound of sphere_series.h, and the assumption it rests on.
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>

#include "bessel_blocks.h"
#include "geometry.h"
#include "sphere_series.h"

using namespace sss;

namespace {

struct Case {
  Medium medium;
  double radius;
};

const Case kCases[] = {{{1.0, 0.01, 1.3}, 10.0},  {{1.0, 0.01, 1.3}, 1000.0},
                       {{1.0, 0.0, 1.3}, 100.0},  {{0.5, 5.0, 1.3}, 10.0},
                       {{0.01, 10.0, 1.3}, 1.0},  {{1.0, 1.0, 1.3}, 100.0},
                       {{0.99, 0.01, 1.3}, 1.01}, {{100, 10, 2.0}, 50.0},
                       {{1.0, 1e-9, 1.0}, 300.0}};

}  // namespace

TEST_CASE("the tail bound is never below the true tail", "[core][series]") {
  for (const Case& c : kCases) {
    const MediumQuantities q = derive(c.medium);
    const SphereGeometry g = sphere_geometry(q, c.radius);
    const double scale = free_space_term(q, g, surface_point(0.0, c.radius));
    for (double tolerance : {1e-4, 1e-8, 1e-12, 1e-16}) {
      const SeriesCoefficients cut =
          sphere_series_coefficients(q, g, tolerance * scale, std::size_t{1} << 24);
      REQUIRE(cut.converged);
      CHECK(cut.tail_bound <= tolerance * scale);
      // The tail summed far beyond the cut (four times the terms, and 2000 more).
      const SeriesCoefficients full =
          sphere_series_coefficients(q, g, 0.0, 4 * cut.c.size() + 2000);
      const double true_tail =
          std::accumulate(full.c.begin() + cut.c.size(), full.c.end(), 0.0);
      INFO(to_string(c.medium) << ", R0 = " << c.radius << ", tolerance " << tolerance
                               << ": terms " << cut.c.size() << ", true tail " << true_tail
                               << ", bound " << cut.tail_bound);
      CHECK(true_tail <= cut.tail_bound);
      // The bound is useful, not only safe: within a few decades of the truth.
      CHECK(cut.tail_bound < 1e4 * true_tail + 1e-300);
    }
  }
}

TEST_CASE("the tail bound's assumptions hold up to every case's cut", "[core][series]") {
  // The bound assumes the step ratio of ρ'ρ⁰ non-increasing in ν, s_ν(kR0) decreasing in
  // ν and (2m+1) I_ν K_ν(kR) ≤ 1; checked over all orders the default tolerance uses.
  for (const Case& c : kCases) {
    const MediumQuantities q = derive(c.medium);
    const SphereGeometry g = sphere_geometry(q, c.radius);
    const double scale = free_space_term(q, g, surface_point(0.0, c.radius));
    const std::size_t orders =
        sphere_series_coefficients(q, g, 1e-16 * scale, std::size_t{1} << 24).c.size() + 2;
    const long double k = q.sigma_tr_per_mm, r0 = c.radius;
    const long double r_src = r0 - q.z0_mm, r_bnd = r0 + q.zb_mm;
    const auto rho_src = rho_sequence(k, r_src, r_bnd, (long double)q.z0_mm + q.zb_mm, orders);
    const auto rho_srf = rho_sequence(k, r0, r_bnd, q.zb_mm, orders);
    const auto s_surface = s_sequence(k * r0, orders);
    const auto ik = ik_sequence(k * r_bnd, orders);
    for (std::size_t m = 0; m < orders; ++m) {
      if (m > 0 && s_surface[m] > s_surface[m - 1]) FAIL("s_nu increases at m = " << m);
      if ((2 * m + 1) * ik[m] > 1 + 1e-18L) FAIL("(2m+1) I K > 1 at m = " << m);
    }
    long double previous = INFINITY;
    std::size_t violations = 0;
    for (std::size_t m = 0; m + 1 < orders; ++m) {
      if (rho_src[m + 1] == 0 || rho_srf[m + 1] == 0) break;
      const long double step = (rho_src[m + 1] / rho_src[m]) * (rho_srf[m + 1] / rho_srf[m]);
      violations += step > previous * (1 + 1e-17L);
      previous = step;
    }
    INFO(to_string(c.medium) << ", R0 = " << c.radius << ", orders " << orders);
    CHECK(violations == 0);
  }
}

TEST_CASE("a term budget too small is reported as not converged", "[core][series]") {
  const MediumQuantities q = derive({1.0, 0.0, 1.3});
  const SphereGeometry g = sphere_geometry(q, 1e4);
  const SeriesCoefficients s = sphere_series_coefficients(q, g, 1e-18, 5000);
  CHECK_FALSE(s.converged);
  CHECK(s.c.size() == 5000);
  CHECK(s.tail_bound > 1e-18);
}
