// Bounded building blocks of the sphere series (PHYSICS.md §5), never forming I_ν or K_ν:
// s_ν(x) = I_{ν+1}(x)/(x I_ν(x)), t_ν(x) = x K_{ν+1}(x)/K_ν(x), I_ν K_ν and
// ρ_ν(a, c) = I_ν(a)/I_ν(c), ν = m + 1/2. The steps are those of sphere_recurrences.h.
#pragma once

#include <cstddef>
#include <vector>

namespace sss {

using CoefficientReal = long double;

// An order above `top` from which the backward s recurrence, started from SSS_S_START,
// has damped its start error by e^{-50} before it reaches `top`, for every x ≤ x_max.
// The damping per step is I_{ν+1}/I_{ν−1} ≈ exp(−2 asinh(ν/x)).
std::size_t backward_start_order(std::size_t top, CoefficientReal x_max);

// s_ν at `n_args` arguments (squares x2[j], largest argument x_max) for orders
// m0..m0+count−1, written to out[j][0..count).
void backward_s_block(std::size_t m0, std::size_t count, int n_args,
                      const CoefficientReal* x2, CoefficientReal x_max,
                      CoefficientReal* const* out);

// ρ_{1/2}(k r_a, k r_c) = sqrt(c/a) e^{a−c} expm1(−2a)/expm1(−2c); gap = r_c − r_a
// passed separately to avoid cancellation; k = 0 gives the limit sqrt(r_a/r_c).
CoefficientReal rho_half(CoefficientReal k, CoefficientReal r_a, CoefficientReal r_c,
                         CoefficientReal gap);

// Whole sequences for orders 0..count−1, for tests and diagnostics.
std::vector<CoefficientReal> s_sequence(CoefficientReal x, std::size_t count);
std::vector<CoefficientReal> t_sequence(CoefficientReal x, std::size_t count);
std::vector<CoefficientReal> ik_sequence(CoefficientReal x, std::size_t count);
std::vector<CoefficientReal> rho_sequence(CoefficientReal k, CoefficientReal r_a,
                                          CoefficientReal r_c, CoefficientReal gap,
                                          std::size_t count);

}  // namespace sss
