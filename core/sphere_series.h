// The exact diffusion solution for a sphere (arXiv 1010.2623, with the sign of the image
// series fixed; PHYSICS.md §3): R(θ) = [F(θ) + Σ_m c_m P_m(cos θ)]/(4π), F the closed-form
// free-space term, c_m > 0 the correction series built from bounded quantities (§5).
#pragma once

#include <atomic>
#include <cstddef>
#include <exception>
#include <vector>

#include "geometry.h"
#include "medium.h"

namespace sss {

struct SphereGeometry {
  double radius_mm;        // R0
  double source_radius_mm; // r' = R0 − z0
  double boundary_mm;      // R = R0 + zb, where the fluence vanishes
};

SphereGeometry sphere_geometry(const MediumQuantities& q, double radius_mm);

struct SeriesCoefficients {
  std::vector<double> c;     // c_0..c_M (terms = c.size())
  double tail_bound = 0;     // bound on Σ_{m>M} c_m, see below
  double sum = 0;            // Σ c_m
  double order_weighted_sum = 0;  // Σ m c_m, scales the rounding estimate
  bool converged = false;    // tail_bound ≤ requested absolute tolerance
};

// Computes c_m in O(M) until the tail bound is below tolerance_abs (in the units of c_m,
// i.e. 4π mm^-2), or max_terms. The bound uses (2m+1) I_ν K_ν ≤ 1 (t_ν ≥ 2ν), s_ν
// decreasing in ν, and the step ratio of ρ'ρ⁰ non-increasing in ν; the last is not proved
// here but checked numerically up to every test case's cut (tests/core/test_series_bound):
//   Σ_{m>M} c_m ≤ P ρ'_{M+1} ρ⁰_{M+1} [ (M + k²R0² s_M(kR0))/(R0(1−Q)) + 1/(R0(1−Q)²) ],
// P = (r'R0)^{-1/2}, Q the last step ratio of ρ'ρ⁰. Done in long double: the running
// products of ρ gather one rounding per order, m·2^-64 in all (≈ 20 ε at m = 1e6), which
// the Legendre rounding model's per-order term covers.
SeriesCoefficients sphere_series_coefficients(const MediumQuantities& q,
                                              const SphereGeometry& g,
                                              double tolerance_abs, std::size_t max_terms,
                                              const std::atomic<bool>* cancel = nullptr);

// Thrown when a computation sees its cancel flag set (a newer request superseded it).
struct Cancelled : std::exception {
  const char* what() const noexcept override { return "computation cancelled"; }
};

// Closed-form free-space term F(θ) = (k + 1/d)(R0 − r' cos θ) e^{−kd}/d² with
// d² = z0² + 4 R0 r' h and R0 − r' cos θ = z0 + 2 r' h (h = sin²(θ/2)).
double free_space_term(const MediumQuantities& q, const SphereGeometry& g,
                       const SurfacePoint& p);

}  // namespace sss
