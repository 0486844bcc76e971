// The entering power of a distant light and its Funk–Hecke moments (PHYSICS.md §7):
// h(μ) = μ Ft(η, μ) for μ > 0, else 0, and e_m = 2π ∫₀¹ h(t) P_m(t) dt, so that a zonal
// kernel Σ a_m P_m(cos θ) seen by the clamped, Fresnel-weighted cosine gives
// Σ a_m e_m P_m(cos γ).
//
// e_m for m < M0 by composite Gauss–Legendre after two integrations by parts (O(M0²),
// once per η); for m ≥ M0 by the endpoint expansion at t = 0, the only point where h is not
// analytic (the clamp): with (2n+1) P_n = P'_{n+1} − P'_{n−1} and P_{n±1}(1) = 1,
//   I_n[g] = ∫₀¹ g P_n = [−g(0)(P_{n+1}(0) − P_{n−1}(0)) − I_{n+1}[g'] + I_{n−1}[g']]/(2n+1),
// applied K times, which leaves O(K M) work and a remainder below (2/(2(m−K)+1))^K ∫₀¹|h^(K)|.
// The derivatives of h at 0 come from truncated Taylor arithmetic.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <vector>

#include "optics/fresnel.h"  // fresnel_transmittance_in, normal_transmittance

namespace sss {

// The clamped, Fresnel-weighted cosine h(μ) = μ Ft(η, μ) for μ > 0, else 0.
double entering_power_density(double eta, double mu);

struct EnteringMoments {
  std::vector<double> value;  // e_m
  std::vector<double> error;  // bound on |computed − true| per order (rounding, remainder)
};

// e_m for m < terms, shared between callers (cached for the last few η). A given (η, m)
// always gets the same bits, whatever was asked before.
std::shared_ptr<const EnteringMoments> entering_moments(double eta, std::size_t terms,
                                                        const std::atomic<bool>* cancel = nullptr);

// The moments alone, for tests and other kernels (η is validated).
std::vector<double> entering_power_moments(double eta, std::size_t terms);

// A bound on sup_{n ≥ m} |e_n|, decreasing in m: the integration by parts above to depth
// 6 with |P_n(0)| ≤ √(2/(π n)) (Bernstein), or 4π Ft(η,1)/(2m+1) if smaller.
class MomentBound {
 public:
  explicit MomentBound(double eta);
  double operator()(std::size_t m) const;

 private:
  double eta_;
  std::vector<double> derivative_at_0_;  // |h^(k)(0)|, k < depth
  double variation_ = 0;                  // ∫₀¹ |h^(depth)| dt, with margin
};

}  // namespace sss
