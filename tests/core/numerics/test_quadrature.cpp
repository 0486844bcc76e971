// The quadrature rules (core/numerics/quadrature.h) against the integrals they promise
// exactly, and Gauss–Laguerre against closed forms beyond its degree.
#include <catch2/catch.hpp>
#include <cmath>

#include "numerics/quadrature.h"
#include "tolerances.h"

using namespace sss;
using sss::test::kEps;

TEST_CASE("Quadrature rules integrate the polynomials they promise", "[numerics]") {
  for (std::size_t n : {1u, 5u, 20u, 64u}) {
    const QuadratureRule& r = gauss_legendre(n);
    for (std::size_t k = 0; k <= 2 * n - 1; ++k) {
      double sum = 0;
      for (std::size_t i = 0; i < n; ++i) sum += r.weight[i] * std::pow(r.node[i], double(k));
      const double exact = k % 2 ? 0.0 : 2.0 / (k + 1);
      // Newton converges to the last bit; n weights each within a few ulps.
      CHECK(std::fabs(sum - exact) <= 8 * n * kEps);
    }
  }
  const KronrodRule& gk = gauss_kronrod_15();
  for (int k = 0; k <= 22; ++k) {
    double kronrod = 0, gauss = 0;
    for (int i = 0; i < 15; ++i) {
      kronrod += gk.kronrod_weight[i] * std::pow(gk.node[i], k);
      gauss += gk.gauss_weight[i] * std::pow(gk.node[i], k);
    }
    const double exact = k % 2 ? 0.0 : 2.0 / (k + 1);
    CHECK(std::fabs(kronrod - exact) <= 32 * kEps);  // 15 addends, 33-digit constants
    if (k <= 13) CHECK(std::fabs(gauss - exact) <= 32 * kEps);
  }
}

TEST_CASE("Gauss-Laguerre integrates e^-x times the polynomials it promises", "[numerics]") {
  for (std::size_t n : {1u, 8u, 16u, 24u}) {
    const QuadratureRule& r = gauss_laguerre(n);
    REQUIRE(r.node.size() == n);
    for (std::size_t i = 1; i < n; ++i) CHECK(r.node[i] > r.node[i - 1]);
    // ∫ x^k e^{−x} = k!: the k-th moments, relative, up to degree 2n − 1. The addends
    // w_i x_i^k are positive and each within a few ulps (Newton to the last bit; the
    // weights from L_n' by the three-term recurrence, ~n ulps), so 4n ulps.
    double factorial = 1;
    for (std::size_t k = 0; k <= 2 * n - 1; ++k) {
      if (k > 0) factorial *= static_cast<double>(k);
      double sum = 0;
      for (std::size_t i = 0; i < n; ++i) sum += r.weight[i] * std::pow(r.node[i], double(k));
      INFO("n = " << n << ", k = " << k);
      CHECK(std::fabs(sum / factorial - 1) <= 4 * n * kEps);
    }
  }
  // Beyond its degree: ∫ cos x e^{−x} dx = 1/2, with the rule's error term
  // (n!)²/(2n)! · max |f^{(2n)}| ≤ (n!)²/(2n)!: 1.7e-9 at n = 16, 3e-14 at n = 24.
  for (std::size_t n : {16u, 24u}) {
    const QuadratureRule& r = gauss_laguerre(n);
    double sum = 0, bound = 1;
    for (std::size_t i = 0; i < n; ++i) sum += r.weight[i] * std::cos(r.node[i]);
    for (std::size_t k = 1; k <= n; ++k) bound *= static_cast<double>(k) / static_cast<double>(n + k);
    CHECK(std::fabs(sum - 0.5) <= bound + 64 * kEps);
  }
}
