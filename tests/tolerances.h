// Every tolerance of the test suite, with the reason it is what it is.
#pragma once

#include <cfloat>
#include <cstddef>

namespace sss::test {

constexpr double kEps = DBL_EPSILON;

// Issue #2's accuracy contract for the double CPU path against the 30-digit reference:
// relative where the reference exceeds kSignificantFractionOfPeak of the case's peak,
// absolute (in units of the peak) below it, where the series sums terms far larger than
// its result (PHYSICS.md §5).
constexpr double kReferenceRelative = 1e-12;
constexpr double kReferenceAbsoluteOfPeak = 1e-15;
constexpr double kSignificantFractionOfPeak = 1e-3;

// Issue #3's contract for the float OpenCL path: relative, where the reference exceeds
// 1e-4 of the peak. (The mixed float/double sum is far inside it: its float part is
// budgeted at 1e-10 of the peak.)
constexpr double kFloatRelative = 1e-5;
constexpr double kFloatSignificantFractionOfPeak = 1e-4;

// Closed-form dipoles in double: a handful of roundings in sqrt, exp and four products;
// 16 ε covers them with room (exp itself is within 1 ulp in glibc).
constexpr double kClosedFormRelative = 16 * kEps;

// Bounded Bessel blocks in long double against Boost.Math in long double at moderate
// arguments: Boost's I_ν, K_ν are good to a few hundred long-double ulps (≈1e-17) there,
// and ratios of two of them double that; 1e-15 is two decades above, far below double ε
// times the orders involved, so a wrong recurrence or start value cannot hide in it.
constexpr double kBlocksRelative = 1e-15;

// Kelvin limit σa = 0: c_m against m r'^m R0^{m−1}/R^{2m+1} in long double. The series
// value is rounded once to double (ε/2, with pow's own error: 1 ε); the running long-double
// product of a constant step gathers up to ~1.5 long-double ulps an order, m·1.5·2^-64.
inline double kelvin_relative(std::size_t m) {
  return kEps + 1.5 * static_cast<double>(m) * static_cast<double>(LDBL_EPSILON) / 2;
}

// Flux by quadrature of the computed profile (composite 20-point Gauss–Legendre on
// geometrically graded panels) against the closed form: the quadrature itself is good to
// ~1e-13 on these smooth profiles (checked by halving the panels), so 1e-11 separates it
// from any modelling error, which shows at 1e-4 or more (a missing term, a wrong sign).
constexpr double kFluxRelative = 1e-11;

// Issue #12's requirement for the source/boundary models (point|beam × extrapolated|robin)
// against the independent mpmath reference (tests/data/make_model_reference.py, whose own
// estimated error is ≤ 1e-16 relative): relative, at s ≥ 0.5 mm. The issue sets it at the
// accuracy a renderer can use, well below the diffusion model's own error, and loose
// enough for the beams' slowly converging depth-integrated series (beam/robin's
// coefficients fall only like 1/m); below 0.5 mm the beams diverge (1/s, log s) and only
// the honesty check below applies.
constexpr double kModelReferenceRelative = 1e-6;
constexpr double kModelReferenceMinDistanceMm = 0.5;
// The program's exact_error must cover |exact − reference|, allowing the reference its own
// error (its est_rel_err, with this safety factor, as the estimate is not a strict bound)
// and the final rounding of the double result (ε/2, doubled).
constexpr double kModelReferenceErrorSafety = 4;
constexpr double kModelReferenceRoundingRelative = 2 * kEps;

}  // namespace sss::test
