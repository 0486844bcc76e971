// (a) The double CPU path against the independent 30-digit mpmath reference
// (tests/data/make_sphere_reference.py), over every hard case of issue #2.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "reference_table.h"
#include "tolerances.h"

using namespace sss;
using namespace sss::test;

TEST_CASE("exact profile matches the 30-digit reference on every hard case",
          "[core][sphere][reference]") {
  const auto cases = load_reference(default_reference_path());
  REQUIRE(cases.size() >= 15);
  std::printf("%-22s %8s %8s %12s %14s %14s %9s\n", "case", "terms", "ref", "max rel",
              "max abs/peak", "err/estimate", "resolved");
  for (const ReferenceCase& c : cases) {
    const Profile p = sphere_profile(c.medium, c.radius_mm, c.distance_mm);
    const ReferenceScore s = score_profile(c, p);
    std::printf("%-22s %8zu %8ld %12.3g %14.3g %14.3g %5zu/%zu\n", c.name.c_str(), p.terms,
                c.reference_terms, s.max_relative, s.max_absolute_of_peak,
                s.worst_error_over_estimate, s.resolved, c.exact.size());
    INFO(c.name << ": worst relative error at s = " << c.distance_mm[s.worst_row] << " mm");
    CHECK(p.converged);
    CHECK(s.max_relative <= kReferenceRelative);
    CHECK(s.max_absolute_of_peak <= kReferenceAbsoluteOfPeak);
    CHECK(s.worst_error_over_estimate <= 1.0);  // the estimate is never below the truth
    for (std::size_t i = 0; i < c.exact.size(); ++i) {
      REQUIRE(std::isfinite(p.exact[i]));
      if (c.exact[i] > kSignificantFractionOfPeak * c.peak()) CHECK(p.significant(i));
    }
    // Only the documented rows may be unresolved in the reference.
    if (c.name != "paper_R10000") CHECK(s.unresolved_reference == 0);
  }
}

TEST_CASE("dipoles match the reference's closed forms", "[core][dipole][reference]") {
  for (const ReferenceCase& c : load_reference(default_reference_path())) {
    const Profile p = sphere_profile(c.medium, c.radius_mm, c.distance_mm);
    const long double peak = c.peak();
    const MediumQuantities q = derive(c.medium);
    for (std::size_t i = 0; i < c.exact.size(); ++i) {
      INFO(c.name << " at s = " << c.distance_mm[i]);
      REQUIRE(!std::isnan(c.dipole_sphere[i]));
      // e^{−kr} has condition number kr: the few ε of rounding in r (r ≤ s + zv) grow by it.
      const double far = q.sigma_tr_per_mm * (c.distance_mm[i] + q.z0_mm + 2 * q.zb_mm);
      const double tolerance = kClosedFormRelative + 4 * far * kEps;
      for (auto [computed, expected] :
           {std::pair<double, long double>{p.dipole[i], c.dipole_sphere[i]},
            std::pair<double, long double>{p.planar_dipole[i], c.dipole_planar[i]}}) {
        const long double error = std::fabs(computed - expected);
        if (expected > 1e-300L) {
          CHECK(static_cast<double>(error / expected) <= tolerance);
        } else {  // below double's normal range: absolute, as for the exact solution
          CHECK(static_cast<double>(error / peak) <= kReferenceAbsoluteOfPeak);
        }
      }
    }
  }
}
