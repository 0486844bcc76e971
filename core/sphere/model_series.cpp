#include "sphere/model_series.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <thread>

#include "bessel_blocks.h"
#include "numerics/parallel_for.h"
#include "numerics/quadrature.h"
#include "sphere_recurrences.h"

namespace sss {
namespace {

using Real = CoefficientReal;

constexpr std::size_t kBlock = 4096;
constexpr std::size_t kTailCheckEvery = 8;
constexpr Real kBoundMargin = 1 + 1e-12L;
constexpr int kDepthNodesPerPanel = 16;
// The beam's weight σt' e^{−σt' t} is below e^{−50} ≈ 2e-22 of its start beyond this many
// mean free paths: the depth integrals stop there (or at the far pole, 2R0).
constexpr double kDepthCutoff = 50;
// A node adds nothing past the order where U_m ≤ (r/R0)^m < e^{−46} ≈ 1e-20 of its weight.
constexpr double kNegligibleLog = 46;
// The beam's free term in u (beam_free_term): panels at most this wide in u, over which
// the exponent falls by at most max(kFreeFallFirst, D/kFreeFallShare), D its fall before.
constexpr double kFreeWidth = 3, kFreeWidthRobin = 4, kFreeFallFirst = 8,
                 kFreeFallShare = 1.5;
// The robin beam's Kummer terms: α exact and kFitted more fitted at late orders; the
// series keeps its exact coefficients below kKummerFrom (a fitted term is large there).
constexpr int kFitted = kKummerTerms - 1;
constexpr std::size_t kKummerFrom = 64;
// Roundings per term of the Kummer sums' closed forms (logarithms, the I_n and Legendre
// recurrences, the products), in units of long double's ε.
constexpr double kClosedFormRoundings = 16;
// Below this many samples the beam's free term is integrated at each; above, tabulated
// (beam_free_terms) on Chebyshev panels of degree kTableDegree, at most kTableWidth wide
// in ln θ, that get kTableShare of the relative target for their nodes and again for
// their interpolation; panels narrower than kTableNarrowest, or where F is below
// kTableSmallest, are integrated point by point.
constexpr std::size_t kTableMinPoints = 64;
constexpr int kTableDegree = 16;
constexpr double kTableWidth = 2.5, kTableShare = 0.25;
constexpr double kTableNarrowest = 1e-3, kTableSmallest = 1e-280;

// B_m without cancellation: τ = t_ν − (2m+1) = x²/t_{ν−1} (τ_0 = x), σ = x² s_ν(x),
//   B_m = (2m+1)[zb(1 + τ − σ) − 2R0] / [R0 zb (R0 + zb(m + σ)) (2m + 1 + τ + σ)].
Real robin_series_factor(std::size_t m, Real tau, Real sigma, Real r0, Real zb) {
  const Real two_nu = 2 * m + 1;
  return two_nu * (zb * (1 + tau - sigma) - 2 * r0) /
         (r0 * zb * (r0 + zb * (m + sigma)) * (two_nu + tau + sigma));
}

// |B_m| ≤ (2R0 + zb + zb x²/m)/(R0 zb (R0 + zb m)) for m ≥ 2: |τ| ≤ x²/(2m−1) (t_ν ≥ 2ν),
// 0 ≤ σ ≤ x²/(2m+3) (s_ν ≤ 1/(2ν+2)), and 1/(2m−1) + 1/(2m+3) ≤ 1/m.
Real robin_factor_bound(std::size_t m, Real x2, Real r0, Real zb) {
  const Real mm = static_cast<Real>(std::max<std::size_t>(m, 2));
  return (2 * r0 + zb + zb * x2 / mm) / (r0 * zb * (r0 + zb * mm));
}

// Signed height r' = R0 − t of a source at depth t on the axis, and the free terms'
// geometry with the half-angle form on each side of the centre (PHYSICS.md §5, §8).
struct FreeGeometry {
  double d_sq, offset;  // |x − x'|², R0 − r' cos θ
};
FreeGeometry free_geometry(double r0, double depth, const SurfacePoint& p) {
  if (depth <= r0) {
    return {depth * depth + 4 * r0 * (r0 - depth) * p.sin2_half,
            depth + 2 * (r0 - depth) * p.sin2_half};
  }
  const double v = 2 * r0 - depth;  // distance of the source's mirror from the far pole
  return {v * v + 4 * r0 * (r0 - v) * p.cos2_half, v + 2 * (r0 - v) * p.cos2_half};
}

double free_kernel(const MediumQuantities& q, BoundaryModel boundary, const FreeGeometry& g) {
  const double k = q.sigma_tr_per_mm, d = std::sqrt(g.d_sq);
  if (boundary == BoundaryModel::robin) return 2 * std::exp(-k * d) / (q.zb_mm * d);
  if (q.c_phi != 0)  // the flux and fluence exitance: c_e 4πJ + (c_phi/D) 4πDΦ
    return (q.c_e * (k + 1 / d) * g.offset / g.d_sq + q.c_phi / (q.diffusion_mm * d)) *
           std::exp(-k * d);
  return (k + 1 / d) * g.offset * std::exp(-k * d) / g.d_sq;
}

// Panel edges on [0, end] graded geometrically from `first` towards 0 (and towards 2R0
// when the interval reaches it), uniform of width `width` in between.
std::vector<double> graded_edges(double end, double r0, double first_near, double first_far,
                                 double width, double ratio = 2) {
  std::vector<double> e{0.0, end};
  for (double x = first_near; x < std::min(end, r0); x *= ratio) e.push_back(x);
  for (double x = width; x < end; x += width) e.push_back(x);
  if (end >= 2 * r0) {
    for (double x = first_far; x < r0; x *= ratio) e.push_back(2 * r0 - x);
  }
  if (r0 < end) e.push_back(r0);
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end(), [](double a, double b) { return b - a <= 1e-15 * b; }),
          e.end());
  return e;
}

double depth_end(const MediumQuantities& q, double r0) {
  return std::min(2 * r0, kDepthCutoff / q.sigma_t_per_mm);
}

}  // namespace

SurfaceFactors surface_factors(const MediumQuantities& q, double radius_mm,
                               BoundaryModel boundary, std::size_t count) {
  const Real k = q.sigma_tr_per_mm, r0 = radius_mm, zb = q.zb_mm, r_bnd = r0 + zb;
  const Real x0 = k * r0, xr = k * r_bnd;
  const Real x2[2] = {x0 * x0, xr * xr};
  std::vector<Real> s0(count), sr(count);
  Real* out[2] = {s0.data(), sr.data()};
  backward_s_block(0, count, 2, x2, xr, out);
  SurfaceFactors f;
  f.series.resize(count);
  f.total.resize(count);
  f.s_surface.resize(count);
  f.majorant.resize(count);
  Real t0 = x0 + 1, tr = xr + 1, tau = x0;  // t_{1/2}, τ_0 = t_{1/2} − 1
  Real rho = rho_half(k, r0, r_bnd, zb);     // ρ_ν(kR0, kR)
  const Real ratio = 1 - zb / r_bnd;
  for (std::size_t m = 0; m < count; ++m) {
    const Real two_nu = 2 * m + 1, sigma = x2[0] * s0[m];
    const Real ik_r = SSS_IK_PRODUCT(tr, sr[m], x2[1]);
    const Real lambda = (m + sigma) / r0;
    f.s_surface[m] = static_cast<double>(s0[m]);
    if (boundary == BoundaryModel::extrapolated) {
      const Real e = two_nu * lambda * ik_r * rho * rho / r0;
      // The free flux's factor (2m+1)(1/R0² − λ IK(kR0)/R0) = (2m+1)(m+1+τ)/(R0²(2m+1+τ+σ)).
      const Real free = two_nu * (m + 1 + tau) / (r0 * r0 * (two_nu + tau + sigma));
      if (q.c_phi != 0) {
        // The fluence's factors (4πDΦ per U_m): the correction −(2m+1) IK(kR) ρ²/R0 (the
        // flux's e over λ, written without the division), the free term (2m+1) IK(kR0)/R0.
        const Real ce = q.c_e, cphi_d = q.c_phi / q.diffusion_mm;
        const Real fluence = two_nu * ik_r * rho * rho / r0;
        const Real free_fluence = two_nu * SSS_IK_PRODUCT(t0, s0[m], x2[0]) / r0;
        f.series[m] = static_cast<double>(ce * e - cphi_d * fluence);
        f.majorant[m] = static_cast<double>(ce * e + cphi_d * fluence);
        f.total[m] = static_cast<double>(ce * (free + e) + cphi_d * (free_fluence - fluence));
      } else {
        f.series[m] = f.majorant[m] = static_cast<double>(e);
        f.total[m] = static_cast<double>(free + e);
      }
    } else {
      f.series[m] = static_cast<double>(robin_series_factor(m, tau, sigma, r0, zb));
      f.majorant[m] = std::fabs(f.series[m]);
      f.total[m] = static_cast<double>(two_nu / (r0 * (r0 + zb * (m + sigma))));
    }
    rho *= SSS_RHO_STEP_FACTOR(ratio, s0[m], 1 / sr[m]);
    tau = x2[0] / t0;  // τ_{m+1} = x²/t_ν
    t0 = SSS_T_FORWARD(t0, Real(2 * m + 3), x2[0]);
    tr = SSS_T_FORWARD(tr, Real(2 * m + 3), x2[1]);
  }
  return f;
}

SeriesCoefficients point_surface_coefficients(const MediumQuantities& q, double radius_mm,
                                              BoundaryModel boundary, double tolerance_abs,
                                              std::size_t max_terms,
                                              const std::atomic<bool>* cancel) {
  const bool robin = boundary == BoundaryModel::robin;
  const Real k = q.sigma_tr_per_mm, r0 = radius_mm, z0 = q.z0_mm, zb = q.zb_mm;
  const Real r_src = r0 - z0, x0 = k * r0, r_bnd = r0 + zb, xr = k * r_bnd;
  // Arguments of the s blocks: the source, the surface and (extrapolated) the zero sphere.
  const Real x2[3] = {(k * r_src) * (k * r_src), x0 * x0, xr * xr};
  const Real ratio = 1 - z0 / r0;
  Real u = std::sqrt(r0 / r_src) * rho_half(k, r_src, r0, z0);  // U_0
  Real t0 = x0 + 1, tau = x0;
  // Extrapolated: ρ_ν(kR0, kR) and t_ν(kR), as in surface_factors.
  Real rho = robin ? 0 : rho_half(k, r0, r_bnd, zb), tr = xr + 1;
  const Real surface_ratio = 1 - zb / r_bnd;
  const Real ce = q.c_e, cphi_d = q.c_phi / q.diffusion_mm;
  SeriesCoefficients out;
  out.tail_bound = INFINITY;
  Real sum = 0, order_weighted = 0;
  std::vector<Real> s_src(kBlock), s_srf(kBlock), s_bnd(kBlock);
  Real* s_out[3] = {s_src.data(), s_srf.data(), s_bnd.data()};
  std::size_t block = 64;
  for (std::size_t m0 = 0; m0 < max_terms && !out.converged;
       m0 += block, block = std::min(kBlock, 2 * block)) {
    if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
    const std::size_t count = std::min(block, max_terms - m0);
    backward_s_block(m0, count, robin ? 2 : 3, x2, robin ? x0 : xr, s_out);
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t m = m0 + i;
      const Real sigma = x2[1] * s_srf[i];
      Real factor;
      if (robin) {
        factor = robin_series_factor(m, tau, sigma, r0, zb);
      } else {  // c_e E_m minus c_phi/D times the fluence's (2m+1) IK(kR) ρ²/R0
        const Real two_nu = 2 * m + 1, fluence = two_nu * SSS_IK_PRODUCT(tr, s_bnd[i], x2[2]) * rho * rho / r0;
        factor = ce * (m + sigma) / r0 * fluence - cphi_d * fluence;
        rho *= SSS_RHO_STEP_FACTOR(surface_ratio, s_srf[i], 1 / s_bnd[i]);
        tr = SSS_T_FORWARD(tr, Real(2 * m + 3), x2[2]);
      }
      const Real c_m = factor * u;
      out.c.push_back(static_cast<double>(c_m));
      sum += c_m;
      order_weighted += m * std::fabs(c_m);
      const Real step = SSS_RHO_STEP_FACTOR(ratio, s_src[i], 1 / s_srf[i]);
      u *= step;
      tau = x2[1] / t0;
      t0 = SSS_T_FORWARD(t0, Real(2 * m + 3), x2[1]);
      if (m % kTailCheckEvery != kTailCheckEvery - 1) continue;
      if (u == 0) {
        out.tail_bound = 0;
        out.converged = true;
        break;
      }
      if (!(step < 1)) continue;
      Real tail;
      if (robin) {
        // Σ_{m'>m} |B_m'| U_m' ≤ b(m+1) U_{m+1}/(1 − Q), b decreasing in m.
        tail = kBoundMargin * robin_factor_bound(m + 1, x2[1], r0, zb) * u / (1 - step);
      } else {
        // |F_n| ≤ b(n) ρ_n² with b(n) = (c_e (n + x0²/(2n+3))/R0 + c_phi/D)/R0 ((2n+1) IK ≤ 1,
        // σ ≤ x0²/(2n+3)), ρ falling by R0/R an order at least and U by Q: the tail from
        // n = m + 1 is at most ρ_n² U_n [b(n)/(1 − q) + c_e q/(R0² (1 − q)²)], q = Q (R0/R)².
        const Real n = m + 1, qq = step * surface_ratio * surface_ratio;
        const Real b = (ce * (n + x2[1] / (2 * n + 3)) / r0 + cphi_d) / r0;
        tail = kBoundMargin * rho * rho * u *
               (b / (1 - qq) + ce * qq / (r0 * r0 * (1 - qq) * (1 - qq)));
      }
      out.tail_bound = static_cast<double>(tail);
      if (tail <= tolerance_abs) {
        out.converged = true;
        break;
      }
    }
  }
  out.sum = static_cast<double>(sum);
  out.order_weighted_sum = static_cast<double>(order_weighted);
  return out;
}

double point_free_term(const MediumQuantities& q, const SphereGeometry& g,
                       BoundaryModel boundary, const SurfacePoint& p) {
  if (boundary == BoundaryModel::extrapolated && q.c_phi == 0) return free_space_term(q, g, p);
  return free_kernel(q, boundary, free_geometry(g.radius_mm, q.z0_mm, p));
}

// Eight nodes side by side in GCC's vector type, and two such groups at once: their
// recurrences are independent, so the divisions of the backward s recurrence pipeline
// instead of waiting on each other (one group alone is bound by the division's latency).
// One clone per instruction set, picked at load time.
typedef double Lanes __attribute__((vector_size(64)));

namespace {

constexpr std::size_t kLanes = 8, kChains = 2;

// One group's per-lane start: U_0, r/R0, (k r)², cosine and weight, and its order count.
struct LaneGroup {
  Lanes ratio, x2, u, w, x;
  std::size_t orders = 1;
  double x_max = 0;
  bool on_axis = true;  // every cosine ±1: P_m = x^m without the recurrence
};

// Past the order where U_m ≤ (r/R0)^m < e^{−kNegligibleLog} a node adds nothing.
std::size_t orders_needed(double depth, double r0, std::size_t count) {
  const double decay = -std::log1p(-depth / r0);
  return decay > 0 ? static_cast<std::size_t>(
                         std::min<double>(count, 2 + kNegligibleLog / decay))
                   : count;
}

LaneGroup load_group(const MediumQuantities& q, double r0, std::size_t count,
                     const SourceNodes& nodes, std::size_t g0) {
  const double k = q.sigma_tr_per_mm;
  const std::size_t n = nodes.radius.size(), lanes = std::min(kLanes, n - g0);
  LaneGroup g;
  for (std::size_t l = 0; l < kLanes; ++l) {
    const std::size_t j = g0 + std::min(l, lanes - 1);
    const double r = nodes.radius[j], depth = nodes.depth[j];
    g.ratio[l] = r / r0;
    g.x2[l] = (k * r) * (k * r);
    g.x_max = std::max(g.x_max, k * r);
    g.w[l] = l < lanes ? nodes.weight[j] : 0.0;
    g.x[l] = nodes.cosine[j];
    g.on_axis = g.on_axis && std::fabs(nodes.cosine[j]) == 1;
    g.u[l] = std::sqrt(r0 / r) * static_cast<double>(rho_half(k, r, r0, depth));
    g.orders = std::max(g.orders, orders_needed(depth, r0, count));
  }
  return g;
}

Lanes* aligned(std::vector<double>& v) {
  return reinterpret_cast<Lanes*>((reinterpret_cast<std::uintptr_t>(v.data()) + 63) &
                                  ~std::uintptr_t{63});
}

// acc[m] += Σ_lanes w U_m P_m(x) for kChains groups; s_buffer and sums are scratch and
// the per-lane sums (reduced by the caller). a, b: the Legendre recurrence's
// (2m+1)/(m+1), m/(m+1).
__attribute__((target_clones("avx512f", "avx2", "default"))) void accumulate_chains(
    double k, const double* inv_surface, const double* a, const double* b, LaneGroup* g,
    std::size_t chains, std::vector<double>& s_buffer, Lanes* lane_sums) {
  const Lanes zero = {0, 0, 0, 0, 0, 0, 0, 0}, one = zero + 1.0;
  std::size_t orders = 1;
  double x_max = 0;
  bool on_axis = true;
  for (std::size_t c = 0; c < chains; ++c) {
    orders = std::max(orders, g[c].orders);
    x_max = std::max(x_max, g[c].x_max);
    on_axis = on_axis && g[c].on_axis;
  }
  Lanes* s = nullptr;
  if (k > 0) {
    // s_ν(k r_j) per order, chain c of order m at s[m * kChains + c].
    s_buffer.resize((orders + 1) * kChains * kLanes + kLanes);
    s = aligned(s_buffer);
    const std::size_t start = backward_start_order(orders, x_max);
    Lanes sv[kChains];
    for (std::size_t c = 0; c < kChains; ++c)
      for (std::size_t l = 0; l < kLanes; ++l)
        sv[c][l] = c < chains ? SSS_S_START(start + 0.5, g[c].x2[l]) : 0.0;
    const Lanes x2[kChains] = {g[0].x2, chains > 1 ? g[1].x2 : zero};
    for (std::size_t m = start; m > orders; --m)
      for (std::size_t c = 0; c < kChains; ++c)
        sv[c] = SSS_S_BACKWARD(sv[c], 2.0 * m + 1, x2[c]);
    for (std::size_t m = orders; m > 0; --m)
      for (std::size_t c = 0; c < kChains; ++c)
        s[(m - 1) * kChains + c] = sv[c] = SSS_S_BACKWARD(sv[c], 2.0 * m + 1, x2[c]);
  }
  for (std::size_t c = 0; c < chains; ++c) {
    Lanes u = g[c].u, p = one, p_prev = zero;
    const Lanes w = g[c].w, x = g[c].x, ratio = g[c].ratio;
    for (std::size_t m = 0; m < g[c].orders; ++m) {
      lane_sums[m] += w * u * p;
      if (on_axis) {
        p *= x;
      } else {
        const Lanes next = a[m] * x * p - b[m] * p_prev;
        p_prev = p;
        p = next;
      }
      const Lanes un =
          k > 0 ? u * ratio * s[m * kChains + c] * inv_surface[m] : u * ratio;
      u = un > 1e-250 ? un : zero;  // no subnormals in the deep lanes
    }
  }
}

}  // namespace

void accumulate_source_moments(const MediumQuantities& q, double radius_mm,
                               const std::vector<double>& s_surface,
                               const SourceNodes& nodes, std::vector<double>& acc) {
  const double r0 = radius_mm, k = q.sigma_tr_per_mm;
  const std::size_t count = acc.size(), n = nodes.radius.size();
  // Per-order constants: 1/s_ν(kR0), and the Legendre recurrence's (2m+1)/(m+1), m/(m+1).
  std::vector<double> inv_surface(count), a(count), b(count);
  for (std::size_t m = 0; m < count; ++m) {
    inv_surface[m] = k > 0 ? 1 / s_surface[m] : 1.0;
    a[m] = (2.0 * m + 1) / (m + 1.0);
    b[m] = m / (m + 1.0);
  }
  // The per-lane sums over groups (reduced across lanes at the end), in a double buffer
  // aligned by hand for the vectors.
  std::vector<double> s_buffer, sums_buffer((count + 1) * kLanes, 0.0);
  Lanes* const lane_sums = aligned(sums_buffer);
  for (std::size_t g0 = 0; g0 < n; g0 += kChains * kLanes) {
    LaneGroup g[kChains];
    std::size_t chains = 0;
    for (; chains < kChains && g0 + chains * kLanes < n; ++chains)
      g[chains] = load_group(q, r0, count, nodes, g0 + chains * kLanes);
    accumulate_chains(k, inv_surface.data(), a.data(), b.data(), g, chains, s_buffer,
                      lane_sums);
  }
  for (std::size_t m = 0; m < count; ++m) {
    double sum = 0;
    for (std::size_t l = 0; l < kLanes; ++l) sum += lane_sums[m][l];
    acc[m] += sum;
  }
}

std::vector<double> beam_depth_moments(const MediumQuantities& q, double radius_mm,
                                       const std::vector<double>& s_surface, std::size_t count,
                                       const std::atomic<bool>* cancel) {
  const double r0 = radius_mm, st = q.sigma_t_per_mm;
  const double end = depth_end(q, r0);
  const double first = r0 / (2.0 * std::max<std::size_t>(count, 1));
  const std::vector<double> edges =
      graded_edges(end, r0, first, first, std::min(2 / st, 0.5 * r0));
  const QuadratureRule& gl = gauss_legendre(kDepthNodesPerPanel);
  // Nodes on each side of the centre; P_m(±1) = (±1)^m gives the far side's sign.
  SourceNodes nodes;
  for (std::size_t e = 0; e + 1 < edges.size(); ++e) {
    const double a = edges[e], b = edges[e + 1], mid = 0.5 * (a + b), half = 0.5 * (b - a);
    for (int j = 0; j < kDepthNodesPerPanel; ++j) {
      const double t = mid + half * gl.node[j];
      const double w = half * gl.weight[j] * st * std::exp(-st * t);
      if (t <= r0)
        nodes.add(r0 - t, t, w, 1.0);
      else
        nodes.add(t - r0, 2 * r0 - t, w, -1.0);
    }
  }
  if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
  // One share of the nodes per hardware thread, cut at whole pairs of lane groups where
  // the work (a node costs the orders it needs, see load_group) is split evenly.
  const std::size_t n = nodes.radius.size(), unit = kChains * kLanes;
  std::vector<double> work(n + 1, 0.0);
  for (std::size_t j = 0; j < n; ++j)
    work[j + 1] = work[j] + static_cast<double>(orders_needed(nodes.depth[j], r0, count));
  const std::size_t shares = std::max<std::size_t>(
      1,
      std::min<std::size_t>(std::thread::hardware_concurrency(), (n + unit - 1) / unit));
  std::vector<std::size_t> cut{0};
  for (std::size_t t = 1; t < shares; ++t) {
    const double target = work[n] * static_cast<double>(t) / static_cast<double>(shares);
    const std::size_t j = static_cast<std::size_t>(
        std::lower_bound(work.begin(), work.end(), target) - work.begin());
    cut.push_back(std::max(cut.back(), std::min(n, (j + unit / 2) / unit * unit)));
  }
  cut.push_back(n);
  std::vector<std::vector<double>> partial(shares, std::vector<double>(count, 0.0));
  parallel_for(
      shares,
      [&](std::size_t t) {
        SourceNodes share;
        for (std::size_t j = cut[t]; j < cut[t + 1]; ++j)
          share.add(nodes.radius[j], nodes.depth[j], nodes.weight[j], nodes.cosine[j]);
        accumulate_source_moments(q, r0, s_surface, share, partial[t]);
      },
      cancel);
  std::vector<double> moments(count, 0.0);
  for (const std::vector<double>& p : partial)
    for (std::size_t m = 0; m < count; ++m) moments[m] += p[m];
  return moments;
}

namespace {

// The free term in depth, for a surface point on the axis (θ = 0 or π, where the
// substitution below degenerates).
FreeTermValue beam_free_term_in_depth(const MediumQuantities& q, double radius_mm,
                                      BoundaryModel boundary, const SurfacePoint& p,
                                      double rel_tol) {
  const double r0 = radius_mm, st = q.sigma_t_per_mm;
  const double end = depth_end(q, r0);
  // The integrand peaks where the source passes the surface point: on the scale of the
  // chord from the entry point near t = 0, of the chord from the far pole near t = 2R0.
  const double near = 2 * r0 * std::sqrt(p.sin2_half), far = 2 * r0 * std::sqrt(p.cos2_half);
  // Panels growing fourfold from a quarter of the chord: the adaptive rule refines where
  // that is too coarse, and few panels start where it is not.
  const std::vector<double> edges = graded_edges(end, r0, std::max(near / 4, 1e-12 * r0),
                                                 std::max(far / 4, 1e-12 * r0),
                                                 std::min(4 / st, 0.5 * r0), 4);
  auto integrand = [&](double t) {
    return st * std::exp(-st * t) * free_kernel(q, boundary, free_geometry(r0, t, p));
  };
  const AdaptiveValue v = adaptive_kronrod(integrand, edges, rel_tol);
  return {v.value, v.error};
}

}  // namespace

FreeTermValue beam_free_term(const MediumQuantities& q, double radius_mm,
                             BoundaryModel boundary, const SurfacePoint& p,
                             double rel_tol) {
  const double r0 = radius_mm, st = q.sigma_t_per_mm, k = q.sigma_tr_per_mm;
  // The surface point's foot on the axis at depth t* = 2R0h, at ρ = R0 sin θ from it:
  // d² = (t − t*)² + ρ². With t = t* + ρ sinh u, d = ρ cosh u and dt = d du, so the
  // near-singularity at t = t* ± iρ (the kernels' 1/d) leaves the integrand.
  const double h = p.sin2_half, c = p.cos2_half;
  const double foot = 2 * r0 * h, far_pole = 2 * r0 * c, rho = 2 * r0 * std::sqrt(h * c);
  if (!(rho > 0)) return beam_free_term_in_depth(q, r0, boundary, p, rel_tol);
  const double end = depth_end(q, r0), beyond = end >= 2 * r0 ? far_pole : end - foot;
  const double u_begin = -std::asinh(foot / rho), u_end = std::asinh(beyond / rho);
  const bool robin = boundary == BoundaryModel::robin;
  auto integrand = [&](double u) {
    // sinh and cosh from one expm1 of |u|, accurate at small |u|.
    const double em = std::expm1(std::fabs(u)),
                 sh = std::copysign(0.5 * em * (em + 2) / (em + 1), u);
    const double t = std::max(0.0, foot + rho * sh),
                 d = rho * (1 + 0.5 * em * em / (em + 1));
    const double w = st * std::exp(-st * t - k * d);
    if (robin) return 2 * w / q.zb_mm;  // 2e^{−kd}/(zb d) · dt/du
    // R0 − r' cos θ (r' = R0 − t) without cancellation: from t near the entry, from
    // v = 2R0 − t = 2R0 − t* − ρ sinh u near the far pole.
    const double offset =
        t <= r0 ? foot + t * (c - h) : far_pole + (far_pole - rho * sh) * (h - c);
    if (q.c_phi != 0)  // flux and fluence: + (c_phi/D) e^{−kd}/d · dt/du
      return w * (q.c_e * (k + 1 / d) * offset / d + q.c_phi / q.diffusion_mm);
    return w * (k + 1 / d) * offset / d;  // (k + 1/d) offset e^{−kd}/d² · dt/du
  };
  // The exponent E = −σt' t − k d falls monotonically in u (σt' > k). Panels over which
  // it falls by at most max(kFreeFallFirst, D/kFreeFallShare), D its fall before the
  // panel (the panel weighs e^{−D} of the first), of width at most kFreeWidth in u
  // (robin: the integrand is entire; extrapolated: poles of 1/d at u = ±iπ/2); cut where
  // D reaches kDepthCutoff.
  auto exponent = [&](double u) {
    return -st * std::max(0.0, foot + rho * std::sinh(u)) - k * rho * std::cosh(u);
  };
  auto slope = [&](double u) {  // −E'
    return rho * (st * std::cosh(u) + k * std::sinh(u));
  };
  const double width = robin ? kFreeWidthRobin : kFreeWidth;
  std::vector<double> edges{u_begin};
  const double e_begin = exponent(u_begin);
  for (double fall = 0; edges.back() < u_end && fall < kDepthCutoff;
       fall = e_begin - exponent(edges.back())) {
    const double step = std::min(
        width, std::max(kFreeFallFirst, fall / kFreeFallShare) / slope(edges.back()));
    edges.push_back(std::min(u_end, edges.back() + step));
  }
  const AdaptiveValue v = adaptive_kronrod(integrand, edges, rel_tol);
  return {v.value, v.error};
}

double legendre_inverse_pair_sum(const SurfacePoint& p, bool far) {
  return 1 - 2 * std::log1p(std::sqrt(far ? p.cos2_half : p.sin2_half));
}

double legendre_inverse_triple_sum(const SurfacePoint& p, bool far) {
  // ½[Σ P_m/m − 2 Σ P_m/(m+1) + Σ P_m/(m+2)] with the generating function's integrals,
  // the logarithms of σ = sin(θ/2) collected: σ² ln σ − (1 + σ²) ln(1 + σ) + ¼ + σ.
  const double s2 = far ? p.cos2_half : p.sin2_half, s = std::sqrt(s2);
  const double log_s = s2 > 0 ? 0.5 * std::log(s2) : 0.0;  // σ² ln σ → 0
  return s2 * log_s - (1 + s2) * std::log1p(s) + 0.25 + s;
}

namespace {

// ln F on a panel of u ∈ [a, b] by Chebyshev interpolation at the kTableDegree + 1 points
// of the second kind (u = ln θ, or −ln(π − θ)); F > 0 and its logarithm is smooth in u
// (the poles' θ^{−1}, ln θ and θ^n ln θ terms are smooth in ln θ).

struct TablePanel {
  double a, b;
  bool valid;  // false: F under/overflows there, or ln F is not resolved
  double coef[kTableDegree + 1];  // Chebyshev coefficients of ln F
  double error;                   // estimated relative error of F on the panel
};

}  // namespace

std::vector<FreeTermValue> beam_free_terms(const MediumQuantities& q, double radius_mm,
                                           BoundaryModel boundary,
                                           const std::vector<SurfacePoint>& points,
                                           double rel_tol) {
  std::vector<FreeTermValue> out(points.size());
  if (points.size() < kTableMinPoints) {
    for (std::size_t i = 0; i < points.size(); ++i)
      out[i] = beam_free_term(q, radius_mm, boundary, points[i], rel_tol);
    return out;
  }
  // Each side of θ = π/2 in its own variable: u = ln θ near the entry; near the far pole
  // u = −ln(π − θ) when the beam reaches it (F diverges there too), else u = θ.
  const bool far_pole = depth_end(q, radius_mm) >= 2 * radius_mm;
  auto variable = [&](const SurfacePoint& p, bool far) {
    if (!far) return std::log(p.theta);
    return far_pole ? -std::log(2 * std::asin(std::sqrt(p.cos2_half))) : p.theta;
  };
  auto point_at = [&](double u, bool far) {
    SurfacePoint p;
    if (!far || !far_pole) {
      p.theta = far ? u : std::exp(u);
      const double s = std::sin(0.5 * p.theta);
      p.sin2_half = s * s;
      p.cos2_half = 1 - p.sin2_half;
      if (p.theta > 0.5 * M_PI) {
        const double c = std::cos(0.5 * p.theta);
        p.cos2_half = c * c;
      }
    } else {
      const double phi = std::exp(-u), c = std::sin(0.5 * phi);  // π − θ
      p.theta = M_PI - phi;
      p.cos2_half = c * c;
      p.sin2_half = 1 - p.cos2_half;
    }
    return p;
  };
  for (int side = 0; side < 2; ++side) {
    const bool far = side == 1;
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < points.size(); ++i)
      if ((points[i].sin2_half > 0.5) == far) members.push_back(i);
    if (members.empty()) continue;
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i : members) {
      const double u = variable(points[i], far);
      lo = std::min(lo, u);
      hi = std::max(hi, u);
    }
    // Panels of width ≤ kTableWidth in u, halved while the last coefficients say the
    // interpolant misses kTableShare of the target; a side with fewer points than its
    // first panels' nodes is integrated point by point.
    const int first = std::max(1, static_cast<int>(std::ceil((hi - lo) / kTableWidth)));
    if (!(hi - lo > kTableNarrowest) ||
        members.size() <= std::size_t(first) * (kTableDegree + 1)) {
      for (std::size_t i : members)
        out[i] = beam_free_term(q, radius_mm, boundary, points[i], rel_tol);
      continue;
    }
    std::vector<TablePanel> done;
    std::vector<std::pair<double, double>> todo;
    for (int k = 0; k < first; ++k)
      todo.emplace_back(lo + (hi - lo) * k / first, lo + (hi - lo) * (k + 1) / first);
    while (!todo.empty()) {
      const auto [a, b] = todo.back();
      todo.pop_back();
      TablePanel panel{a, b, true, {}, 0};
      double g[kTableDegree + 1], node_error = 0;
      for (int j = 0; j <= kTableDegree; ++j) {
        const double x = std::cos(M_PI * j / kTableDegree);
        const FreeTermValue v = beam_free_term(
            q, radius_mm, boundary, point_at(0.5 * (a + b) + 0.5 * (b - a) * x, far),
            kTableShare * rel_tol);
        g[j] = std::log(v.value);
        node_error = std::max(node_error, v.error / v.value);
        panel.valid = panel.valid && std::isfinite(g[j]) && std::isfinite(node_error) &&
                      v.value > kTableSmallest;
      }
      if (!panel.valid) {  // its members are integrated one by one
        done.push_back(panel);
        continue;
      }
      // Coefficients by the cosine transform of the values at the extrema.
      for (int k = 0; k <= kTableDegree; ++k) {
        double sum = 0;
        for (int j = 0; j <= kTableDegree; ++j) {
          const double w = (j == 0 || j == kTableDegree) ? 0.5 : 1.0;
          sum += w * g[j] * std::cos(M_PI * j * k / kTableDegree);
        }
        panel.coef[k] = sum * (k == 0 || k == kTableDegree ? 1.0 : 2.0) / kTableDegree;
      }
      double scale = 0;
      for (double v : g) scale = std::max(scale, std::fabs(v));
      // Interpolation: the last two coefficients, four times (geometric decay by ≥ 2 per
      // order assumed); values: the nodes' quadrature and the logarithm's rounding.
      const double tail = 4 * std::max(std::fabs(panel.coef[kTableDegree - 1]),
                                       std::fabs(panel.coef[kTableDegree]));
      panel.error = tail + node_error + 16 * DBL_EPSILON * scale;
      if (tail > kTableShare * rel_tol) {
        if (b - a > kTableNarrowest) {
          todo.emplace_back(a, 0.5 * (a + b));
          todo.emplace_back(0.5 * (a + b), b);
          continue;
        }
        panel.valid = false;
      }
      done.push_back(panel);
    }
    for (std::size_t i : members) {
      const double u = variable(points[i], far);
      const TablePanel* panel = &done.front();
      for (const TablePanel& t : done)
        if (u >= t.a && u <= t.b) panel = &t;
      if (!panel->valid) {
        out[i] = beam_free_term(q, radius_mm, boundary, points[i], rel_tol);
        continue;
      }
      // Clenshaw on the Chebyshev series at x ∈ [−1, 1].
      const double x =
          std::clamp((2 * u - panel->a - panel->b) / (panel->b - panel->a), -1.0, 1.0);
      double b1 = 0, b2 = 0;
      for (int k = kTableDegree; k > 0; --k) {
        const double b0 = 2 * x * b1 - b2 + panel->coef[k];
        b2 = b1;
        b1 = b0;
      }
      const double ln_f = x * b1 - b2 + panel->coef[0];
      const double value = std::exp(ln_f);
      out[i] = {value, value * (panel->error + 8 * DBL_EPSILON * (1 + std::fabs(ln_f)))};
    }
  }
  return out;
}

namespace {

// S_j = Σ_{m≥1} P_m(x)/(m)_j for j = 2..kRisingSumMax at x = 1 − 2σ² (out[j]):
// 1/(m)_j = Σ_i (−1)^i C(j−1, i)/(m+i) / (j−1)!, with Σ_{m≥1} P_m/m = −ln(σ(1 + σ)) and
// Σ_{m≥1} P_m/(m+i) = I_{i−1} − 1/i, I_n = ∫₀¹ yⁿ g dy of the generating function
// g = (1 − 2xy + y²)^{−½}: I_0 = ln(1 + 1/σ), I_1 = 2σ − 1 + x I_0,
// (n+1) I_{n+1} = 2σ + (2n+1) x I_n − n I_{n−1}. In long double: the terms are ~ln(1/σ),
// their combination ~1/(j−1)!.
void rising_sums(long double s2, long double* out, long double* magnitude) {
  using L = long double;
  constexpr int kMax = kRisingSumMax;
  const L s = std::sqrt(s2), x = 1 - 2 * s2;
  if (!(s > 0)) {  // x = 1: Σ_{m≥1} 1/(m)_j = 1/((j−1)(j−1)!)
    L factorial = 1;
    for (int j = 2; j <= kMax; ++j)
      magnitude[j] = out[j] = 1 / ((j - 1) * (factorial *= j - 1));
    return;
  }
  const L log_s = std::log(s), i0 = std::log1p(s) - log_s;
  L t[kMax] = {-log_s - std::log1p(s), i0 - 1};  // T_i = Σ_{m≥1} P_m/(m+i)
  L i_prev = i0, i_cur = 2 * s - 1 + x * i0;
  for (int n = 1; n + 1 < kMax; ++n) {
    t[n + 1] = i_cur - L(1) / (n + 1);
    const L i_next = (2 * s + (2 * n + 1) * x * i_cur - n * i_prev) / (n + 1);
    i_prev = i_cur;
    i_cur = i_next;
  }
  L factorial = 1;
  for (int j = 2; j <= kMax; ++j) {
    factorial *= j - 1;
    L sum = 0, size = 0, binomial = 1;
    for (int i = 0; i < j; ++i) {
      sum += ((i & 1) ? -binomial : binomial) * t[i];
      size += binomial * std::fabs(t[i]);
      binomial = binomial * (j - 1 - i) / (i + 1);
    }
    out[j] = sum / factorial;
    magnitude[j] = size / factorial;  // what the combination's rounding is relative to
  }
}

}  // namespace

long double legendre_inverse_rising_sum(const SurfacePoint& p, bool far, int j) {
  long double s[kRisingSumMax + 1], magnitude[kRisingSumMax + 1];
  rising_sums(far ? p.cos2_half : p.sin2_half, s, magnitude);
  return s[j];
}

double BeamSeries::tail_at(const SurfacePoint& p) const {
  const double m = static_cast<double>(c.c.size());
  if (tail_power <= 0) return c.tail_bound;
  // Σ_{m'>M} C/m'^p ≤ C M^{1−p}/(p−1); with Bernstein's factor Σ C √(2/(π sin θ)) m'^{−p−½}.
  const double plain = tail_constant * std::pow(m, 1 - tail_power) / (tail_power - 1);
  const double sin_theta = 2 * std::sqrt(p.sin2_half * p.cos2_half);
  if (!(sin_theta > 0)) return plain;
  const double bernstein = tail_constant * std::sqrt(2 / (M_PI * sin_theta)) *
                           std::pow(m, 0.5 - tail_power) / (tail_power - 0.5);
  return std::min(plain, bernstein);
}

double BeamSeries::closed_form_at(const SurfacePoint& p, double* rounding) const {
  if (rounding) *rounding = 0;
  if (tail_power <= 0) return 0;
  // Σ_j (near_j S_j(x) + far_j S_j(−x)), less the orders m < kummer_from that the series
  // keeps (head), in long double: the two agree to the small tail that is wanted.
  using L = long double;
  L near[kRisingSumMax + 1], far[kRisingSumMax + 1], near_size[kRisingSumMax + 1],
      far_size[kRisingSumMax + 1], sum = 0, size = 0;
  rising_sums(p.sin2_half, near, near_size);
  rising_sums(p.cos2_half, far, far_size);
  for (int j = 0; j < kKummerTerms; ++j) {
    sum += kummer_near[j] * near[j + 2] + kummer_far[j] * far[j + 2];
    size += std::fabs(kummer_near[j]) * near_size[j + 2] +
            std::fabs(kummer_far[j]) * far_size[j + 2];
  }
  const L x = 1 - 2 * static_cast<L>(p.sin2_half);
  L p_prev = 1, p_cur = x;  // P_0, P_1
  for (std::size_t m = 1; m < head.size(); ++m) {
    sum -= head[m] * p_cur;
    size += std::fabs(head[m] * p_cur);
    const L p_next = ((2 * m + 1) * x * p_cur - m * p_prev) / (m + 1);
    p_prev = p_cur;
    p_cur = p_next;
  }
  // A few long double roundings per term (logarithms, recurrences), and the final one.
  if (rounding)
    *rounding = static_cast<double>(kClosedFormRoundings * LDBL_EPSILON * size) +
                DBL_EPSILON * std::fabs(static_cast<double>(sum));
  return static_cast<double>(sum);
}

BeamSeries beam_series(const MediumQuantities& q, double radius_mm, BoundaryModel boundary,
                       double tolerance_abs, double theta_min, std::size_t max_terms,
                       const std::atomic<bool>* cancel) {
  const double r0 = radius_mm, zb = q.zb_mm, st = q.sigma_t_per_mm;
  BeamSeries out;
  if (boundary == BoundaryModel::extrapolated) {
    // E_m falls like (R0/R)^{2m} for every depth (|Ū_m| ≤ 1): the point source's bound
    // of sphere_series.h with r' = R0 caps the tail; grow the order count until it holds.
    std::size_t count = std::min<std::size_t>(max_terms, 64 + static_cast<std::size_t>(20 * r0 / zb));
    for (;;) {
      const SurfaceFactors f = surface_factors(q, r0, boundary, count);
      // Tail of E: geometric with the last step ratio (E_m decreasing from its maximum on;
      // the flux-and-fluence factors, of either sign, through their positive majorant).
      const std::vector<double>& e_bound = f.majorant;
      std::size_t m_cut = count;
      double tail = INFINITY;
      for (std::size_t m = 8; m + 1 < count; ++m) {
        const double step = e_bound[m + 1] / e_bound[m];
        if (!(step < 1)) continue;
        const double bound = e_bound[m + 1] / (1 - step) * 1.01;  // 1% margin on Q's drift
        if (bound <= tolerance_abs) {
          m_cut = m + 1;
          tail = bound;
          break;
        }
      }
      if (std::isfinite(tail) || count >= max_terms) {
        const std::vector<double> u = beam_depth_moments(q, r0, f.s_surface, m_cut, cancel);
        out.c.c.resize(m_cut);
        for (std::size_t m = 0; m < m_cut; ++m) {
          out.c.c[m] = f.series[m] * u[m];
          out.c.sum += out.c.c[m];
          out.c.order_weighted_sum += m * std::fabs(out.c.c[m]);
        }
        out.c.tail_bound = std::isfinite(tail) ? tail : e_bound.back() * count;
        out.c.converged = std::isfinite(tail);
        return out;
      }
      count = std::min(max_terms, 2 * count);
    }
  }
  // Robin: the asymptotics of c_m in closed form (Kummer), (near_j + (−1)^m
  // far_j)/(m)_{j+2}: α = near_0, far_0 exactly, the next kFitted fitted at late orders;
  // the series keeps the O(m^{−3−kFitted}) rest from kummer_from on and the exact c_m
  // before it.
  out.kummer_near[0] = st * (zb - 2 * r0) / (zb * zb);
  out.kummer_far[0] =
      depth_end(q, r0) >= 2 * r0 ? out.kummer_near[0] * std::exp(-2 * st * r0) : 0.0;
  out.tail_power = 3 + kFitted;
  const double x0 = q.sigma_tr_per_mm * r0;
  // Past the orders where the asymptotics set in (m ≫ R0/zb, kR0, σt' R0).
  std::size_t count = std::min<std::size_t>(
      max_terms, 256 + static_cast<std::size_t>(8 * (r0 / zb + x0 + st * r0)));
  out.kummer_from = std::min<std::size_t>(kKummerFrom, count / 4);
  const SurfacePoint at_min = surface_point(theta_min * r0, r0);
  auto rising = [](std::size_t m, int j) {  // (m)_j = m(m+1)···(m+j−1)
    double r = 1;
    for (int i = 0; i < j; ++i) r *= static_cast<double>(m + i);
    return r;
  };
  for (int pass = 0;; ++pass) {
    const SurfaceFactors f = surface_factors(q, r0, boundary, count);
    const std::vector<double> u = beam_depth_moments(q, r0, f.s_surface, count, cancel);
    std::vector<double>& c = out.c.c;
    c.assign(count, 0.0);
    for (std::size_t m = 0; m < count; ++m) {
      c[m] = f.series[m] * u[m];
      if (m == 0) continue;
      c[m] -= (out.kummer_near[0] + ((m & 1) ? -out.kummer_far[0] : out.kummer_far[0])) /
              rising(m, 2);
    }
    // Per parity, c_m (m)_3 = Σ_i a_i/((m+3)···(m+2+i)) + O(m^{−kFitted}), i < kFitted,
    // from the first kFitted of: the parity's last order, those nearest 7/8 and 3/4 of
    // it.
    double coef[2][kKummerTerms - 1] = {};
    const std::size_t last = count - 1;
    // Without sources near the far pole (e^{−2σt'R0} below the series' reach) the
    // alternating part is not fitted: one fit from the last orders serves both parities.
    const bool far = std::fabs(out.kummer_far[0]) > 1e-16 * std::fabs(out.kummer_near[0]);
    for (std::size_t parity = 0; parity < (far ? 2 : 1); ++parity) {
      const std::size_t top = far ? last - ((last & 1) != parity) : last;
      const std::size_t at[3] = {top, top - 2 * (top / 16), top - 2 * (top / 8)};
      double a[3][4];
      for (int i = 0; i < kFitted; ++i) {
        a[i][0] = 1;
        for (int k = 1; k < kFitted; ++k)
          a[i][k] = a[i][k - 1] / static_cast<double>(at[i] + 2 + k);
        a[i][kFitted] = c[at[i]] * rising(at[i], 3);
      }
      for (int col = 0; col < kFitted;
           ++col)  // Gaussian elimination, columns ~ 1, 1/m, 1/m²
        for (int row = col + 1; row < kFitted; ++row) {
          const double r = a[row][col] / a[col][col];
          for (int k = col; k <= kFitted; ++k) a[row][k] -= r * a[col][k];
        }
      for (int row = kFitted - 1; row >= 0; --row) {
        double v = a[row][kFitted];
        for (int k = row + 1; k < kFitted; ++k) v -= a[row][k] * coef[parity][k];
        coef[parity][row] = v / a[row][row];
      }
    }
    if (!far)
      for (int i = 0; i < kFitted; ++i) coef[1][i] = coef[0][i];
    for (int i = 0; i < kFitted; ++i) {
      out.kummer_near[i + 1] = 0.5 * (coef[0][i] + coef[1][i]);
      out.kummer_far[i + 1] = 0.5 * (coef[0][i] - coef[1][i]);
    }
    // The Kummer terms at the orders the series keeps exact, for closed_form_at.
    out.head.assign(out.kummer_from, 0.0L);
    for (std::size_t m = 1; m < out.kummer_from; ++m) {
      long double pochhammer = static_cast<long double>(m) * (m + 1);  // (m)_2
      for (int j = 0; j < kKummerTerms; ++j) {
        if (j > 0) pochhammer *= static_cast<long double>(m + j + 1);  // (m)_{j+2}
        out.head[m] +=
            (out.kummer_near[j] + ((m & 1) ? -out.kummer_far[j] : out.kummer_far[j])) /
            pochhammer;
      }
    }
    out.c.sum = out.c.order_weighted_sum = 0;
    double envelope = 0;
    for (std::size_t m = 1; m < count; ++m) {
      double fitted = 0;
      for (int i = 0; i < kFitted; ++i) fitted += coef[m & 1][i] / rising(m, 3 + i);
      c[m] -= fitted;
      const double md = static_cast<double>(m);
      if (2 * m >= count)
        envelope = std::max(envelope, std::fabs(c[m]) * std::pow(md, out.tail_power));
    }
    // The orders before kummer_from keep their exact c_m (closed_form_at takes them out).
    for (std::size_t m = 1; m < out.kummer_from; ++m) c[m] = f.series[m] * u[m];
    for (std::size_t m = 0; m < count; ++m) {
      out.c.sum += c[m];
      out.c.order_weighted_sum += m * std::fabs(c[m]);
    }
    out.tail_constant = 2 * envelope;  // a factor 2 over the last half's envelope
    const double tail = out.tail_at(at_min);
    out.c.converged = tail <= tolerance_abs;
    out.c.tail_bound = tail;
    if (out.c.converged || count >= max_terms || pass >= 4) return out;
    const double grow =
        std::max(1.5, 1.2 * std::pow(tail / tolerance_abs, 1 / (out.tail_power - 0.5)));
    count = std::min<std::size_t>(max_terms, static_cast<std::size_t>(count * grow));
    out.kummer_from = std::min<std::size_t>(kKummerFrom, count / 4);
  }
}

}  // namespace sss
