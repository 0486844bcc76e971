#include "bessel_blocks.h"

#include <cmath>

#include "sphere_recurrences.h"

namespace sss {
namespace {

using Real = CoefficientReal;

// ∫ asinh(ν/x) dν, from the uniform asymptotics ∂ ln I_ν(x)/∂ν ≈ −asinh(ν/x).
Real damping_integral(Real nu, Real x) {
  return nu * std::asinh(nu / x) - std::sqrt(nu * nu + x * x);
}

}  // namespace

std::size_t backward_start_order(std::size_t top, Real x_max) {
  if (x_max == 0) return top + 1;  // s_ν(0) = 1/(2ν + 2) exactly: nothing to damp
  const Real target = damping_integral(top + 0.5L, x_max) + 25;
  std::size_t order = top + 8, step = 8;
  while (damping_integral(order + 0.5L, x_max) < target) {
    order += step;
    step *= 2;
  }
  return order + 8;
}

void backward_s_block(std::size_t m0, std::size_t count, int n_args, const Real* x2,
                      Real x_max, Real* const* out) {
  constexpr int kMaxArgs = 4;
  const std::size_t top = m0 + count;
  const std::size_t start = backward_start_order(top, x_max);
  Real s[kMaxArgs];
  for (int j = 0; j < n_args; ++j) s[j] = SSS_S_START(start + 0.5L, x2[j]);
  for (std::size_t m = start; m > top; --m) {  // damp the start error: order m−1 from m
    const Real two_nu = 2 * m + 1;
    for (int j = 0; j < n_args; ++j) s[j] = SSS_S_BACKWARD(s[j], two_nu, x2[j]);
  }
  for (std::size_t m = top; m > m0; --m) {
    const Real two_nu = 2 * m + 1;
    for (int j = 0; j < n_args; ++j) out[j][m - 1 - m0] = s[j] = SSS_S_BACKWARD(s[j], two_nu, x2[j]);
  }
}

Real rho_half(Real k, Real r_a, Real r_c, Real gap) {
  if (k == 0) return std::sqrt(r_a / r_c);  // I_ν(ka)/I_ν(kc) → (a/c)^ν
  return std::sqrt(r_c / r_a) * std::exp(-k * gap) *
         (std::expm1(-2 * k * r_a) / std::expm1(-2 * k * r_c));
}

std::vector<Real> s_sequence(Real x, std::size_t count) {
  std::vector<Real> s(count);
  const Real x2 = x * x;
  Real* out[1] = {s.data()};
  backward_s_block(0, count, 1, &x2, x, out);
  return s;
}

std::vector<Real> t_sequence(Real x, std::size_t count) {
  std::vector<Real> t(count);
  Real value = x + 1;  // t_{1/2}
  for (std::size_t m = 0; m < count; ++m) {
    t[m] = value;
    value = SSS_T_FORWARD(value, Real(2 * m + 3), x * x);
  }
  return t;
}

std::vector<Real> ik_sequence(Real x, std::size_t count) {
  const std::vector<Real> s = s_sequence(x, count), t = t_sequence(x, count);
  std::vector<Real> ik(count);
  for (std::size_t m = 0; m < count; ++m) ik[m] = SSS_IK_PRODUCT(t[m], s[m], x * x);
  return ik;
}

std::vector<Real> rho_sequence(Real k, Real r_a, Real r_c, Real gap, std::size_t count) {
  const std::vector<Real> s_a = s_sequence(k * r_a, count), s_c = s_sequence(k * r_c, count);
  std::vector<Real> rho(count);
  Real value = rho_half(k, r_a, r_c, gap);
  for (std::size_t m = 0; m < count; ++m) {
    rho[m] = value;
    value *= SSS_RHO_STEP_FACTOR(r_a / r_c, s_a[m], 1 / s_c[m]);
  }
  return rho;
}

}  // namespace sss
