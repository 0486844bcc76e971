// The Reinsch–Clenshaw Legendre sum against a 50-digit forward recurrence from the same
// (exact) u, and against its own rounding model.
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "legendre_sum.h"
#include "tolerances.h"

using namespace sss;
using Big = boost::multiprecision::cpp_bin_float_50;

namespace {

// Σ c_k P_k(1 − u) by the textbook forward recurrence at 50 digits.
Big reference_sum(const std::vector<double>& c, double u_double) {
  const Big x = Big(1) - Big(u_double);
  Big p_prev = 1, p = x, sum = Big(c[0]);
  if (c.size() > 1) sum += Big(c[1]) * x;
  for (std::size_t k = 1; k + 1 < c.size(); ++k) {
    const Big next = ((2 * k + 1) * x * p - k * p_prev) / (k + 1);
    p_prev = p;
    p = next;
    sum += Big(c[k + 1]) * p;
  }
  return sum;
}

std::vector<double> decaying_coefficients(std::size_t terms, double ratio, bool alternate) {
  std::vector<double> c(terms);
  for (std::size_t k = 0; k < terms; ++k)
    c[k] = (1 + 0.3 * std::sin(0.7 * k)) * (k + 1.0) * std::pow(ratio, double(k)) *
           (alternate && (k % 2) ? -1 : 1);
  return c;
}

double rounding_model(const std::vector<double>& c) {
  double per_term = 0, per_order = 0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    per_term += std::abs(c[k]);
    per_order += k * std::abs(c[k]);
  }
  return test::kEps * (kRoundingsPerTerm * per_term + kRoundingsPerOrder * per_order);
}

}  // namespace

TEST_CASE("low orders reproduce closed-form Legendre polynomials", "[core][legendre]") {
  const std::vector<double> u = {0.0, 0.25, 1.0, 0.75, 1e-9};
  std::vector<double> out(u.size());
  const std::vector<double> p2 = {0, 0, 1};
  legendre_series(p2.data(), p2.size(), u.data(), out.data(), u.size());
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double x = 1 - u[i];
    CHECK(out[i] == Approx((3 * x * x - 1) / 2).margin(4 * test::kEps));
  }
}

TEST_CASE("the sum holds its rounding model from tiny to large angles", "[core][legendre]") {
  // Samples not a multiple of any vector width, so the padded tail group runs too.
  const std::vector<double> u = {0.0, 1e-12, 3e-9, 1e-7, 2.5e-5, 1e-3, 0.02, 0.1,
                                 0.33, 0.5, 0.77, 0.999, 1.0};
  for (const std::string& isa : legendre_series_isas())
  for (bool alternate : {false, true}) {
    for (std::size_t terms : {40u, 2000u, 20000u}) {
      const double ratio = 1 - 8.0 / terms;  // decays over the whole range
      const auto c = decaying_coefficients(terms, ratio, alternate);
      std::vector<double> out(u.size()), flipped(u.size());
      legendre_series_with_isa(isa, c.data(), c.size(), u.data(), out.data(), u.size());
      // The alternate flag sums (−1)^k c_k: flipping the signs back gives the same sum.
      std::vector<double> unflipped(c);
      for (std::size_t k = 1; k < terms; k += 2) unflipped[k] = -unflipped[k];
      legendre_series_with_isa(isa, unflipped.data(), terms, u.data(), flipped.data(), u.size(),
                               true);
      for (std::size_t i = 0; i < u.size(); ++i) CHECK(flipped[i] == out[i]);
      const double model = rounding_model(c);
      double worst_fraction = 0;
      for (std::size_t i = 0; i < u.size(); ++i) {
        const double error = std::abs(static_cast<double>(Big(out[i]) - reference_sum(c, u[i])));
        INFO(isa << ": terms " << terms << " alternate " << alternate << " u " << u[i]);
        CHECK(error <= model);
        worst_fraction = std::max(worst_fraction, error / model);
      }
      WARN("Legendre sum (" << isa << "), " << terms << " terms" << (alternate ? " (alternating)" : "")
                            << ": worst error / rounding model = " << worst_fraction);
    }
  }
}

TEST_CASE("an empty or one-term series sums to zero or c0", "[core][legendre]") {
  const std::vector<double> u = {0.1, 0.9};
  std::vector<double> out(2, 7.0);
  legendre_series(nullptr, 0, u.data(), out.data(), 2);
  CHECK(out[0] == 0.0);
  const double c0 = 2.5;
  legendre_series(&c0, 1, u.data(), out.data(), 2);
  CHECK(out[1] == 2.5);
}
