// A grid over the whole domain (issue #2's, and the fast subset of issue #5's sweep):
// every output finite, the error estimate non-negative, the exact value never more than
// its error bound below zero, the series converged.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "sphere_profile.h"

using namespace sss;

TEST_CASE("no NaN, Inf or unflagged negative value anywhere on a domain grid",
          "[core][sphere][domain]") {
  std::size_t profiles = 0, samples = 0, flagged = 0;
  for (double sigma_s : {0.01, 0.3, 10.0, 100.0})
    for (double sigma_a : {0.0, 1e-9, 1e-3, 0.5, 10.0})
      for (double eta : {1.0, 1.45, 2.0}) {
        const Medium m{sigma_s, sigma_a, eta};
        const double z0 = 1 / (sigma_s + sigma_a);
        for (double radius : {1.01 * z0, 3 * z0, 30.0, 1e3, double(INFINITY)}) {
          if (radius < 1.01 * z0 || radius > 1e4 || (std::isfinite(radius) && radius / z0 > 2e5))
            continue;  // outside the domain, or the corner the Kelvin test covers
          const double end = max_distance_mm(radius);
          std::vector<double> s = {0.0, std::min(end, 0.1 * z0), std::min(end, z0),
                                   std::min(end, 10 * z0)};
          if (std::isfinite(radius)) {
            for (double f : {0.3, 0.5, 0.7, 0.999}) s.push_back(f * end);
            s.push_back(end);
          }
          const Profile p = sphere_profile(m, radius, s);
          ++profiles;
          INFO(to_string(m) << ", R0 = " << radius << ", terms " << p.terms);
          CHECK(p.converged);
          CHECK(std::isfinite(p.peak));
          CHECK(p.peak > 0);
          for (std::size_t i = 0; i < s.size(); ++i) {
            ++samples;
            INFO("s = " << s[i]);
            REQUIRE(std::isfinite(p.exact[i]));
            REQUIRE(std::isfinite(p.exact_error[i]));
            REQUIRE(std::isfinite(p.dipole[i]));
            REQUIRE(std::isfinite(p.planar_dipole[i]));
            REQUIRE(std::isfinite(p.chord_dipole[i]));
            CHECK(p.exact_error[i] >= 0);
            CHECK(p.exact[i] >= -p.exact_error[i]);
            CHECK(p.dipole[i] >= 0);
            flagged += !p.significant(i);
          }
          CHECK(p.significant(0));  // the entry point is always resolved
        }
      }
  std::printf("domain grid: %zu profiles, %zu samples, %zu flagged below_error\n", profiles,
              samples, flagged);
  CHECK(profiles > 200);
}
