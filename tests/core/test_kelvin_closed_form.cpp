// σa = 0 has a closed form: the correction series Σ m r'^m R0^{m−1}/R^{2m+1} P_m(x) is
// the Kelvin image field, (1/(R0 R)) q (x − q)/(1 − 2qx + q²)^{3/2} with q = r'R0/R²
// (the generating function of P_m, differentiated). Evaluated at 50 digits from the
// exact double inputs, it checks the whole double path end to end at the domain's corner
// R0/z0 = 1e6 (1.7e7 terms), where the 30-digit table cannot go.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "kelvin_reference.h"
#include "sphere_profile.h"
#include "tolerances.h"

using namespace sss;

TEST_CASE("sigma_a = 0 matches the Kelvin-image closed form, up to R0/z0 = 1e6",
          "[core][sphere][physics][slow]") {
  struct Case { Medium medium; double radius; };
  const Case cases[] = {{{100.0, 0.0, 1.0}, 1e4},  // R0/z0 = 1e6, most terms in the domain
                        {{1.0, 0.0, 1.3}, 1e4},    {{0.01, 0.0, 2.0}, 1e4},
                        {{100.0, 0.0, 2.0}, 0.0101}, {{3.0, 0.0, 1.5}, 0.5}};
  for (const Case& c : cases) {
    const double z0 = 1 / c.medium.sigma_s_per_mm, end = max_distance_mm(c.radius);
    std::vector<double> s = {0.0};
    for (double f : {0.01, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 1e3, 1e4, 1e5})
      if (f * z0 < end) s.push_back(f * z0);
    for (double f : {0.25, 0.5, 0.75, 0.99}) s.push_back(f * end);
    s.push_back(end);
    const Profile p = sphere_profile(c.medium, c.radius, s);
    const long double peak = kelvin_reference_reflectance(c.medium, c.radius, 0.0);
    double worst_relative = 0, worst_absolute = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const long double expected = kelvin_reference_reflectance(c.medium, c.radius, s[i]);
      const double error = static_cast<double>(std::fabs(p.exact[i] - expected));
      INFO(to_string(c.medium) << ", R0 = " << c.radius << ", s = " << s[i] << ": computed "
                               << p.exact[i] << ", closed form " << expected);
      CHECK(error <= p.exact_error[i]);  // the estimate is honest here too
      if (expected > test::kSignificantFractionOfPeak * peak) {
        worst_relative = std::max(worst_relative, error / static_cast<double>(expected));
      } else {
        worst_absolute = std::max(worst_absolute, error / static_cast<double>(peak));
      }
    }
    INFO(to_string(c.medium) << ", R0 = " << c.radius << ", terms " << p.terms);
    CHECK(worst_relative <= test::kReferenceRelative);
    CHECK(worst_absolute <= test::kReferenceAbsoluteOfPeak);
  }
}
