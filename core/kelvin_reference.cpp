#include "kelvin_reference.h"

#include <boost/math/constants/constants.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>

namespace sss {

long double kelvin_reference_reflectance(const Medium& m, double radius, double distance) {
  using Big = boost::multiprecision::cpp_bin_float_50;
  const Big st = Big(m.sigma_s_per_mm), eta = Big(m.eta);
  const Big z0 = 1 / st, D = 1 / (3 * st);
  // The fit's decimal coefficients taken exactly (the double code rounds them once).
  const Big fdr = Big("-1.440") / (eta * eta) + Big("0.710") / eta + Big("0.668") +
                  Big("0.0636") * eta;
  const Big zb = 2 * (1 + fdr) / (1 - fdr) * D;
  const Big r0 = Big(radius), rs = r0 - z0, rb = r0 + zb;
  const Big h = boost::multiprecision::pow(boost::multiprecision::sin(Big(distance) / r0 / 2), 2);
  const Big d2 = z0 * z0 + 4 * r0 * rs * h, d = boost::multiprecision::sqrt(d2);
  const Big free = (z0 + 2 * rs * h) / (d2 * d);  // (1/d)(R0 − r' cos θ)/d²
  const Big q = rs * r0 / (rb * rb), x = 1 - 2 * h;
  const Big denom = (1 - q) * (1 - q) + 4 * q * h;  // 1 − 2qx + q²
  const Big image = q * (x - q) / (denom * boost::multiprecision::sqrt(denom)) / (r0 * rb);
  return static_cast<long double>((free + image) / (4 * boost::math::constants::pi<Big>()));
}

}  // namespace sss
