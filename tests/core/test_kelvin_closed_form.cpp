// σa = 0 has a closed form: the correction series Σ m r'^m R0^{m−1}/R^{2m+1} P_m(x) is
// the Kelvin image field, (1/(R0 R)) q (x − q)/(1 − 2qx + q²)^{3/2} with q = r'R0/R²
// (the generating function of P_m, differentiated). Evaluated at 50 digits from the
// exact double inputs, it checks the whole double path end to end at the domain's corner
// R0/z0 = 1e6 (1.7e7 terms), where the 30-digit table cannot go.
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "sphere_profile.h"
#include "tolerances.h"

using namespace sss;
using Big = boost::multiprecision::cpp_bin_float_50;

namespace {

// R(θ) for σa = 0 (PHYSICS.md §3 with k = 0), all in 50 digits.
Big kelvin_reflectance(const Medium& m, double radius, double distance) {
  const Big st = Big(m.sigma_s_per_mm), eta = Big(m.eta);
  const Big z0 = 1 / st, D = 1 / (3 * st);
  // Fdr evaluated as the double code does would differ in the last bits; the decimal
  // coefficients are exact in the fit, so take them exactly here.
  const Big fdr = Big("-1.440") / (eta * eta) + Big("0.710") / eta + Big("0.668") +
                  Big("0.0636") * eta;
  const Big zb = 2 * (1 + fdr) / (1 - fdr) * D;
  const Big r0 = Big(radius), rs = r0 - z0, rb = r0 + zb;
  const Big theta = Big(distance) / r0;
  const Big h = boost::multiprecision::pow(boost::multiprecision::sin(theta / 2), 2);
  const Big d2 = z0 * z0 + 4 * r0 * rs * h, d = boost::multiprecision::sqrt(d2);
  const Big free = (z0 + 2 * rs * h) / (d2 * d);
  const Big q = rs * r0 / (rb * rb), x = 1 - 2 * h;
  const Big denom = (1 - q) * (1 - q) + 4 * q * h;  // 1 − 2qx + q²
  const Big image = q * (x - q) / (denom * boost::multiprecision::sqrt(denom)) / (r0 * rb);
  return (free + image) / (4 * boost::math::constants::pi<Big>());
}

}  // namespace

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
    const Big peak = kelvin_reflectance(c.medium, c.radius, 0.0);
    double worst_relative = 0, worst_absolute = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const Big expected = kelvin_reflectance(c.medium, c.radius, s[i]);
      const double error = static_cast<double>(abs(Big(p.exact[i]) - expected));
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
