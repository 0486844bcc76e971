// (c) The bounded building blocks against Boost.Math at moderate arguments, where
// Boost's cyl_bessel_i/k are accurate and do not overflow.
#include <boost/math/special_functions/bessel.hpp>
#include <catch2/catch.hpp>
#include <cmath>

#include "bessel_blocks.h"
#include "tolerances.h"

using namespace sss;
using Real = CoefficientReal;

namespace {

Real relative_error(Real value, Real expected) {
  return std::fabs(value - expected) / std::fabs(expected);
}

const Real kArguments[] = {0.01L, 0.5L, 3.0L, 17.0L, 60.0L};
constexpr std::size_t kOrders = 60;

}  // namespace

TEST_CASE("s_nu = I_{nu+1}/(x I_nu) by backward recurrence matches Boost", "[core][bessel]") {
  for (Real x : kArguments) {
    const auto s = s_sequence(x, kOrders);
    Real worst = 0;
    for (std::size_t m = 0; m < kOrders; ++m) {
      const Real nu = m + 0.5L;
      const Real expected = boost::math::cyl_bessel_i(nu + 1, x) /
                            (x * boost::math::cyl_bessel_i(nu, x));
      worst = std::max(worst, relative_error(s[m], expected));
    }
    INFO("x = " << static_cast<double>(x));
    CHECK(static_cast<double>(worst) < test::kBlocksRelative);
  }
  // At x = 0 the recurrence is exact: s_ν(0) = 1/(2ν + 2).
  const auto s0 = s_sequence(0.0L, 10);
  for (std::size_t m = 0; m < 10; ++m) CHECK(s0[m] == 1 / (2 * (m + 0.5L) + 2));
}

TEST_CASE("t_nu = x K_{nu+1}/K_nu by forward recurrence matches Boost", "[core][bessel]") {
  for (Real x : kArguments) {
    const auto t = t_sequence(x, kOrders);
    Real worst = 0;
    for (std::size_t m = 0; m < kOrders; ++m) {
      const Real nu = m + 0.5L;
      const Real expected = x * boost::math::cyl_bessel_k(nu + 1, x) /
                            boost::math::cyl_bessel_k(nu, x);
      worst = std::max(worst, relative_error(t[m], expected));
    }
    INFO("x = " << static_cast<double>(x));
    CHECK(static_cast<double>(worst) < test::kBlocksRelative);
  }
}

TEST_CASE("the Wronskian product I_nu K_nu matches Boost and tends to 1/(2 nu)",
          "[core][bessel]") {
  for (Real x : kArguments) {
    const auto ik = ik_sequence(x, kOrders);
    Real worst = 0;
    for (std::size_t m = 0; m < kOrders; ++m) {
      const Real nu = m + 0.5L;
      const Real expected =
          boost::math::cyl_bessel_i(nu, x) * boost::math::cyl_bessel_k(nu, x);
      worst = std::max(worst, relative_error(ik[m], expected));
    }
    INFO("x = " << static_cast<double>(x));
    CHECK(static_cast<double>(worst) < test::kBlocksRelative);
  }
  const auto ik0 = ik_sequence(0.0L, 5);
  for (std::size_t m = 0; m < 5; ++m) CHECK(ik0[m] == 1 / (2 * (m + 0.5L)));
}

TEST_CASE("rho_nu(a, c) = I_nu(a)/I_nu(c) by its forward product matches Boost",
          "[core][bessel]") {
  struct Pair { Real k, r_a, r_c; };
  const Pair pairs[] = {{0.174L, 9.0L, 11.7L}, {2.0L, 4.5L, 5.2L}, {0.01L, 1.0L, 3.0L},
                        {9.0L, 3.3L, 3.4L}};
  for (const Pair& p : pairs) {
    const auto rho = rho_sequence(p.k, p.r_a, p.r_c, p.r_c - p.r_a, kOrders);
    Real worst = 0;
    for (std::size_t m = 0; m < kOrders; ++m) {
      const Real nu = m + 0.5L;
      const Real expected = boost::math::cyl_bessel_i(nu, p.k * p.r_a) /
                            boost::math::cyl_bessel_i(nu, p.k * p.r_c);
      worst = std::max(worst, relative_error(rho[m], expected));
      CHECK(rho[m] <= std::pow(p.r_a / p.r_c, nu) * (1 + 1e-15L));  // the §5 bound
    }
    INFO("k = " << static_cast<double>(p.k));
    CHECK(static_cast<double>(worst) < test::kBlocksRelative);
  }
}

TEST_CASE("the backward start order damps more where the argument is large",
          "[core][bessel]") {
  CHECK(backward_start_order(100, 0.0L) == 101);
  CHECK(backward_start_order(100, 10.0L) < backward_start_order(100, 1000.0L));
  // Far above the argument a few dozen orders suffice.
  CHECK(backward_start_order(100000, 10.0L) < 100000 + 64);
}
