// The exact sphere solutions beyond the paper's (issue #12, PHYSICS.md §8): the per-order
// factors of each boundary, the depth moments of the beam of sources, and the free terms.
//
// Every model's exitance is J(θ) = (1/4π) Σ_m f_m U_m P_m(cos θ), with U_m = h_m(r')/h_m(R0)
// the source's moment (h_m = r^{−½} I_{m+½}(kr), ≤ (r'/R0)^m) and f_m the boundary's total
// factor. The part that converges slowly (a source near r = R0) is taken out in closed
// form, a free term F(θ), and the series keeps the rest:
//   extrapolated  F = free-space flux (k + 1/d)(R0 − r' cos θ) e^{−kd}/d², series factor
//                 E_m = (2m+1) λ_m IK_ν(kR) ρ_ν(kR0, kR)²/R0           (PHYSICS.md §5)
//   robin         F = 2 e^{−kd}/(zb d) (the free field counted twice, J = Φ/(2A)), series
//                 factor B_m = (2m+1)[1/(R0²(1 + zb λ_m)) − 2 IK_ν(kR0)/(R0 zb)]
// with λ_m = h_m'/h_m at R0 = m/R0 + k² R0 s_ν(kR0), IK_ν = I_ν K_ν, R = R0 + zb.
#pragma once

#include <atomic>
#include <cstddef>
#include <vector>

#include "geometry.h"
#include "medium.h"
#include "sphere/sphere_model.h"
#include "sphere_series.h"

namespace sss {

// Per-order factors of a boundary at r = R0 for orders 0..count−1.
struct SurfaceFactors {
  std::vector<double> series;     // E_m (extrapolated) or B_m (robin): after the free term
  std::vector<double> total;      // f_m: extrapolated (2m+1)[1/R0² − λ_m(IK(kR0) − IK(kR)ρ²)/R0]
                                  // + ... = the free flux's factor plus E_m; robin
                                  // (2m+1)/(R0²(1 + zb λ_m))
  std::vector<double> s_surface;  // s_ν(kR0), the denominator of the U_m steps
  // A positive majorant of |series| for its tail bounds: `series` itself, but for the
  // flux-and-fluence exitance c_e E_m + (c_phi/D)(2m+1) IK(kR) ρ²/R0 (whose difference
  // `series` is, of either sign).
  std::vector<double> majorant;
};
SurfaceFactors surface_factors(const MediumQuantities& q, double radius_mm,
                               BoundaryModel boundary, std::size_t count);

// The point source's series on the surface factors, c_m = F_m U_m(R0 − z0), in long double:
// robin F_m = B_m, until the rigorous tail bound |B_m| ≤ (2R0 + zb + zb(kR0)²/m)/(R0 zb
// (R0 + zb m)) (m ≥ 2) times U_{M+1}/(1 − Q) is below tolerance_abs (Q the last step ratio
// of U, assumed non-increasing as in sphere_series.h); extrapolated (the flux-and-fluence
// exitance, issue #21) F_m = c_e E_m − (c_phi/D)(2m+1) IK(kR) ρ_m²/R0, with the bound in
// the .cpp. The c_m change sign; `sum` is their signed sum.
SeriesCoefficients point_surface_coefficients(const MediumQuantities& q, double radius_mm,
                                              BoundaryModel boundary, double tolerance_abs,
                                              std::size_t max_terms,
                                              const std::atomic<bool>* cancel = nullptr);

// The free term of the point source at r' = R0 − z0, in the units of the series (4π J):
// extrapolated the flux, free_space_term (sphere_series.h); robin 2 e^{−kd}/(zb d).
double point_free_term(const MediumQuantities& q, const SphereGeometry& g,
                       BoundaryModel boundary, const SurfacePoint& p);

// Sources at radii r_j < R0 (depth_j = R0 − r_j, kept without cancellation), weights w_j
// and cosines x_j of their polar angles about the axis: acc[m] += Σ_j w_j U_m(r_j) P_m(x_j)
// for m < acc.size(). The nodes are taken in groups of consecutive entries (similar depths,
// so callers order them by depth), each group's recurrences run side by side.
struct SourceNodes {
  std::vector<double> radius, depth, weight, cosine;
  void add(double r, double d, double w, double x) {
    radius.push_back(r);
    depth.push_back(d);
    weight.push_back(w);
    cosine.push_back(x);
  }
};
void accumulate_source_moments(const MediumQuantities& q, double radius_mm,
                               const std::vector<double>& s_surface, const SourceNodes& nodes,
                               std::vector<double>& acc);

// The pencil beam: sources on the axis at depth t ∈ [0, 2R0], density σt' e^{−σt' t} per unit
// total strength (PHYSICS.md §8 normalised by α'). Depth moments
//   Ū_m = ∫ σt' e^{−σt' t} sgn(R0 − t)^m U_m(|R0 − t|) dt,  m < count,
// by composite Gauss–Legendre on panels graded towards both poles on the scale R0/count.
std::vector<double> beam_depth_moments(const MediumQuantities& q, double radius_mm,
                                       const std::vector<double>& s_surface, std::size_t count,
                                       const std::atomic<bool>* cancel = nullptr);

// The beam's free term ∫ σt' e^{−σt' t} F(θ; R0 − t) dt by adaptive Gauss–Kronrod, with
// its error estimate (units of 4π J). Diverges at θ = 0 (and at θ = π when the beam
// reaches the far pole): callers refuse θ = 0.
struct FreeTermValue {
  double value = 0, error = 0;
};
FreeTermValue beam_free_term(const MediumQuantities& q, double radius_mm,
                             BoundaryModel boundary, const SurfacePoint& p, double rel_tol);
// The free term at many points: ln F tabulated once per medium and radius, by Chebyshev
// interpolation on panels in ln θ (and ln(π − θ) when the beam reaches the far pole) at
// points where beam_free_term integrates, the panels halved until the last coefficients
// fall below the target; each value's error adds the interpolation's estimate (4× the
// last two coefficients) to the nodes' quadrature estimates. Few points: each integrated.
std::vector<FreeTermValue> beam_free_terms(const MediumQuantities& q, double radius_mm,
                                           BoundaryModel boundary,
                                           const std::vector<SurfacePoint>& points,
                                           double rel_tol);

// The beam's series for either boundary. For robin the moments decay only like 1/m² (the
// sources touch the boundary), so their asymptotics are summed in closed form (Kummer):
//   Σ_j (near_j + (−1)^m far_j)/(m)_{j+2}, (m)_j = m(m+1)···(m+j−1), j = 0..2:
//   near_0 = α = σt'(zb − 2R0)/zb², far_0 = α e^{−2σt'R0} exactly; j = 1, 2 (β, γ)
//   fitted per parity at the last order and the one nearest 7/8 of it (the far part only
//   when the beam reaches the far pole); Σ_{m≥1} P_m(x)/(m)_j from the generating function
//   (legendre_inverse_rising_sum, at −x, i.e. cos(θ/2), for the far pole's alternating
//   part). The series keeps the exact c_m below kummer_from (there a fitted term is far
//   larger than c_m: the closed form, in long double, takes those orders out instead) and
//   the O(1/m⁵) rest above it. Its truncation error at θ is estimated (not bounded) from
//   the last half's envelope C/m⁵, doubled, with Bernstein's
//   |P_m(cos θ)| ≤ √(2/(π m sin θ)). A third fitted term (δ, rest m⁻⁶) needs fewer
//   orders, but its coefficient (~β a², a the order where the asymptotics set in) makes
//   the closed form's long double rounding bound exceed the profile where it is 1e-10 of
//   its peak (Skin1 blue, R0 = 100 mm).
constexpr int kKummerTerms = 3;  // α exact, β and γ fitted
struct BeamSeries {
  SeriesCoefficients c;      // the series part; c.tail_bound is not used for the beam
  // Robin: Kummer terms (near_j + (−1)^m far_j)/(m)_{j+2}, (m)_j = m(m+1)···(m+j−1),
  // taken out of the series from order kummer_from on and summed in closed form there.
  double kummer_near[kKummerTerms] = {}, kummer_far[kKummerTerms] = {};
  std::size_t kummer_from = 1;
  std::vector<long double> head;  // the Kummer terms' value at each m < kummer_from
  double tail_constant = 0;  // C, the envelope of |c_m| m^p beyond the last order
  double tail_power = 0;     // p for robin (after the closed forms), 0 for extrapolated
  // Estimated truncation error at a sample (units of 4π J).
  double tail_at(const SurfacePoint& p) const;
  // The closed-form part at a sample (robin), 0 for extrapolated, and a bound on its
  // rounding (the terms it adds cancel to the tail that is wanted).
  double closed_form_at(const SurfacePoint& p, double* rounding = nullptr) const;
};
// `tolerance_abs` at the smallest θ asked for (`theta_min`, > 0); at most `max_terms` orders.
BeamSeries beam_series(const MediumQuantities& q, double radius_mm, BoundaryModel boundary,
                       double tolerance_abs, double theta_min, std::size_t max_terms,
                       const std::atomic<bool>* cancel = nullptr);

// Σ_{m≥1} P_m(cos θ)/(m(m+1)) = 1 − 2 ln(1 + sin(θ/2)); `far` gives the alternating sum
// Σ (−1)^m P_m/(m(m+1)) = 1 − 2 ln(1 + cos(θ/2)).
double legendre_inverse_pair_sum(const SurfacePoint& p, bool far);
// Σ_{m≥1} P_m(cos θ)/(m(m+1)(m+2)), and its alternating form with `far`.
double legendre_inverse_triple_sum(const SurfacePoint& p, bool far);
// Σ_{m≥1} P_m(cos θ)/(m)_j, (m)_j = m(m+1)···(m+j−1), 2 ≤ j ≤ kRisingSumMax, in long
// double; the alternating form with `far`.
constexpr int kRisingSumMax = 5;
static_assert(kKummerTerms + 1 <= kRisingSumMax, "the Kummer terms' closed forms");
long double legendre_inverse_rising_sum(const SurfacePoint& p, bool far, int j);

}  // namespace sss
