// Σ_{k=0}^{M} c_k P_k(1 − u) at many u at once: Clenshaw's recurrence with Reinsch's
// modification (sphere_recurrences.h), so that x = 1 − u is never formed.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace sss {

// u_j in [0, 1] (θ ≤ π/2; u = 2 sin²(θ/2)). Beyond π/2 use P_k(−x) = (−1)^k P_k(x):
// pass alternate = true (the sum of (−1)^k c_k) and u = 2 cos²(θ/2).
// Vectorised across samples; the widest instruction set the CPU has is chosen at run time.
void legendre_series(const double* c, std::size_t terms, const double* u, double* out,
                     std::size_t samples, bool alternate = false);

// Instruction set the vectorised sum runs with on this CPU ("avx512f", "avx2+fma", "sse2").
const char* legendre_series_isa();

// Every instruction set this CPU can run the sum with, widest first, and the sum forced
// onto one of them (for tests that hold each path to the rounding model).
std::vector<std::string> legendre_series_isas();
void legendre_series_with_isa(const std::string& isa, const double* c, std::size_t terms,
                              const double* u, double* out, std::size_t samples,
                              bool alternate = false);

// Rounding model of the sum, checked in tests/core/test_legendre_sum.cpp: in double,
// |computed − exact| ≤ ε Σ_k (kRoundingsPerTerm + kRoundingsPerOrder·k) |c_k|. Worst-case
// counts: the three fused steps and the tabled constants per order, and an error in P_k
// that can grow linearly with k through the recurrence.
constexpr double kRoundingsPerTerm = 8;
constexpr double kRoundingsPerOrder = 4;

// Floating-point operations per term and sample of the loop (for GFLOP/s figures).
constexpr int kLegendreFlopsPerTerm = 6;  // three FMAs

}  // namespace sss
