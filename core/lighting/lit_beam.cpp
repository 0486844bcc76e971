#include "lighting/lit_beam.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "bessel_blocks.h"
#include "lighting/distant_light.h"
#include "lighting/entering_moments.h"
#include "numerics/parallel_for.h"
#include "numerics/quadrature.h"
#include "sphere/model_series.h"
#include "sphere/planar_models.h"
#include "sphere_recurrences.h"

namespace sss {
namespace {

constexpr int kNodes = 16;             // Gauss–Legendre nodes per β panel
constexpr int kDepthNodes = 12;        // ... per depth (or radius) panel
constexpr double kPhasePerPanel = 12;  // rad of P_m's phase per β panel (two periods)
// Mean free paths after which a chord's sources are dropped: their weight is below 1e-9
// of the first's, and near the exit (where the chord meets the surface again, behind a
// caustic of the refracted rays) they would dominate the series' high orders.
constexpr double kDepthCutoff = 20.7;
// A node adds nothing past the order where U_m ≤ (r/R0)^m < e^{−46} ≈ 1e-20 of its
// weight.
constexpr double kNegligibleLog = 46;

// Eight values side by side in GCC's vector type (as in sphere/model_series.cpp): the
// recurrences of independent nodes pipeline instead of waiting on each other.
typedef double Lanes __attribute__((vector_size(64)));
constexpr std::size_t kLanes = 8;

// A buffer of Lanes aligned by hand (std::vector does not promise 64 bytes); it only
// grows, and keeps what it holds unless zeroed.
struct LaneBuffer {
  std::vector<double> storage;
  Lanes* data = nullptr;
  void resize(std::size_t n) {
    if (storage.size() >= (n + 1) * kLanes) return;
    storage.assign((n + 1) * kLanes, 0.0);
    data = reinterpret_cast<Lanes*>(
        (reinterpret_cast<std::uintptr_t>(storage.data()) + 63) & ~std::uintptr_t{63});
  }
  void zero(std::size_t n) { std::fill(&data[0][0], &data[0][0] + n * kLanes, 0.0); }
};

// U_0 = h_0(r)/h_0(R0) = (R0/r) e^{−k(R0 − r)} expm1(−2kr)/expm1(−2kR0) (1 at k = 0):
// √(R0/r) ρ_{1/2}(kr, kR0) of bessel_blocks.h, in double.
double u_zero(double k, double r, double r0, double depth) {
  if (!(k > 0)) return 1;
  return (r0 / r) * std::exp(-k * depth) * std::expm1(-2 * k * r) / std::expm1(-2 * k * r0);
}

// Orders past which a source at depth d adds nothing: (r/R0)^m < e^{−kNegligibleLog}.
std::size_t useful_orders(double depth, double r0, std::size_t count) {
  const double decay = -std::log1p(-depth / r0);
  return decay > 0 ? static_cast<std::size_t>(
                         std::min<double>(count, 2 + kNegligibleLog / decay))
                   : count;
}

// The incidence quadrature: Gauss nodes in β on panels of kPhasePerPanel/count rad
// (`refine` times finer, for the reference), with the weights of the β integral and of
// the entering power; rays that carry no power are left out.
struct Ray {
  double mu, sin_b, sin_t, cos_t, weight;
};
std::vector<Ray> lit_rays(double eta, std::size_t count, int refine) {
  const QuadratureRule& gl = gauss_legendre(kNodes);
  const std::size_t panels =
      refine * std::max<std::size_t>(
                   4, static_cast<std::size_t>(
                          std::ceil((count + 0.5) * (0.5 * M_PI) / kPhasePerPanel)));
  const double half = 0.25 * M_PI / panels;  // half-width of a β panel
  std::vector<Ray> rays;
  rays.reserve(panels * kNodes);
  for (std::size_t panel = 0; panel < panels; ++panel)
    for (int j = 0; j < kNodes; ++j) {
      const double beta = (2 * panel + 1) * half + half * gl.node[j];
      const double h = entering_power_density(eta, std::cos(beta));
      if (!(h > 0)) continue;
      Ray r;
      r.mu = std::cos(beta);
      r.sin_b = std::sin(beta);
      r.sin_t = r.sin_b / eta;
      r.cos_t = std::sqrt(1 - r.sin_t * r.sin_t);
      r.weight = 2 * M_PI * half * gl.weight[j] * r.sin_b * h;
      rays.push_back(r);
    }
  return rays;
}

// U_m(r_i) = h_m(r_i)/h_m(R0) for m < orders at up to 8·G radii, G groups of eight lanes
// side by side, into u.data[m·G + g][l] for radius 8g + l: the ratio recurrence
// U_{m+1} = U_m (r/R0) s_ν(kr)/s_ν(kR0) from U_0 = √(R0/r) ρ_{1/2}(kr, kR0), s_ν(kr) by the
// backward recurrence. The groups' chains are independent, so G > 1 hides the latency of
// the backward recurrence's division.
template <std::size_t G>
__attribute__((always_inline)) inline void radial_u_groups(
    const MediumQuantities& q, double r0, const std::vector<double>& inv_surface,
    const double* radius, const double* depth, std::size_t n, std::size_t orders,
    LaneBuffer& u_table) {
  const double k = q.sigma_tr_per_mm;
  const Lanes zero = {0, 0, 0, 0, 0, 0, 0, 0};
  Lanes ratio[G], x2[G], u[G];
  double x_max = 0;
  for (std::size_t g = 0; g < G; ++g)
    for (std::size_t l = 0; l < kLanes; ++l) {
      const std::size_t j = std::min(g * kLanes + l, n - 1);
      ratio[g][l] = radius[j] / r0;
      x2[g][l] = (k * radius[j]) * (k * radius[j]);
      x_max = std::max(x_max, k * radius[j]);
      u[g][l] = u_zero(k, radius[j], r0, depth[j]);
    }
  u_table.resize(G * (orders + 1));
  Lanes* const out = u_table.data;
  if (k > 0) {  // s_ν(kr) first, into the table, then overwritten by U
    const std::size_t start = backward_start_order(orders, x_max);
    Lanes sv[G];
    for (std::size_t g = 0; g < G; ++g)
      for (std::size_t l = 0; l < kLanes; ++l) sv[g][l] = SSS_S_START(start + 0.5, x2[g][l]);
    for (std::size_t m = start; m > orders; --m)
      for (std::size_t g = 0; g < G; ++g) sv[g] = SSS_S_BACKWARD(sv[g], 2.0 * m + 1, x2[g]);
    for (std::size_t m = orders; m > 0; --m)
      for (std::size_t g = 0; g < G; ++g)
        out[(m - 1) * G + g] = sv[g] = SSS_S_BACKWARD(sv[g], 2.0 * m + 1, x2[g]);
  }
  for (std::size_t m = 0; m < orders; ++m)
    for (std::size_t g = 0; g < G; ++g) {
      const Lanes s = out[m * G + g];
      out[m * G + g] = u[g];
      const Lanes un = k > 0 ? u[g] * ratio[g] * s * inv_surface[m] : u[g] * ratio[g];
      u[g] = un > 1e-250 ? un : zero;  // no subnormals in the deep lanes
    }
}

// Eight radii: the grid's.
__attribute__((target_clones("avx512f", "avx2", "default")))
void radial_u(const MediumQuantities& q, double r0, const std::vector<double>& inv_surface,
              const double* radius, const double* depth, std::size_t lanes,
              std::size_t orders, LaneBuffer& u_table) {
  radial_u_groups<1>(q, r0, inv_surface, radius, depth, lanes, orders, u_table);
}

// sums[m] (lanes, summed by the caller) = Σ_j w_j P_m(x_j) for m < orders: the scaled
// three-term recurrence (w P_m itself, started from w and w x), 32 nodes at a time in four
// independent chains.
__attribute__((target_clones("avx512f", "avx2", "default")))
void legendre_moments(const std::vector<double>& w, const std::vector<double>& x,
                      std::size_t orders, const double* a, const double* b, Lanes* sums) {
  constexpr std::size_t kChains = 4, kBlock = kChains * kLanes;
  const Lanes zero = {0, 0, 0, 0, 0, 0, 0, 0};
  for (std::size_t m = 0; m < orders; ++m) sums[m] = zero;
  const std::size_t n = w.size();
  for (std::size_t g = 0; g < n; g += kBlock) {
    Lanes xv[kChains], p[kChains], p_prev[kChains];
    for (std::size_t c = 0; c < kChains; ++c)
      for (std::size_t l = 0; l < kLanes; ++l) {
        const std::size_t j = g + c * kLanes + l;
        p[c][l] = j < n ? w[j] : 0.0;
        xv[c][l] = j < n ? x[j] : 0.0;
        p_prev[c][l] = 0;
      }
    for (std::size_t m = 0; m < orders; ++m) {
      sums[m] += (p[0] + p[1]) + (p[2] + p[3]);
      const double am = a[m], bm = b[m];
      for (std::size_t c = 0; c < kChains; ++c) {
        const Lanes next = am * xv[c] * p[c] - bm * p_prev[c];
        p_prev[c] = p[c];
        p[c] = next;
      }
    }
  }
}

// acc[m] += Σ_j w_j U_m(r_j) P_m(x_j) over the nodes [first, last), sixteen at a time in
// two groups of eight lanes (their U_m by radial_u_groups, side by side; callers add the
// nodes along each chord, so neighbours are at similar depths); inv_surface[m] = 1/s_ν(kR0),
// a, b the Legendre recurrence's (2m+1)/(m+1), m/(m+1).
__attribute__((target_clones("avx512f", "avx2", "default")))
void node_moments(const MediumQuantities& q, double r0, const std::vector<double>& inv_surface,
                  const std::vector<double>& a, const std::vector<double>& b,
                  const SourceNodes& nodes, std::size_t first, std::size_t last,
                  std::vector<double>& acc) {
  constexpr std::size_t kGroups = 4, kBlock = kGroups * kLanes;
  const std::size_t count = acc.size();
  LaneBuffer u_table, sums;
  sums.resize(count + 1);
  sums.zero(count + 1);
  Lanes* const lane_sums = sums.data;
  const Lanes zero = {0, 0, 0, 0, 0, 0, 0, 0}, one = zero + 1.0;
  for (std::size_t g0 = first; g0 < last; g0 += kBlock) {
    const std::size_t n = std::min(kBlock, last - g0);
    Lanes w[kGroups], x[kGroups];
    std::size_t orders = 1;
    for (std::size_t g = 0; g < kGroups; ++g)
      for (std::size_t l = 0; l < kLanes; ++l) {
        const std::size_t i = g * kLanes + l, j = g0 + std::min(i, n - 1);
        w[g][l] = i < n ? nodes.weight[j] : 0.0;
        x[g][l] = nodes.cosine[j];
        orders = std::max(orders, useful_orders(nodes.depth[j], r0, count));
      }
    radial_u_groups<kGroups>(q, r0, inv_surface, &nodes.radius[g0], &nodes.depth[g0], n,
                             orders, u_table);
    const Lanes* const u = u_table.data;
    Lanes p[kGroups], p_prev[kGroups];
    for (std::size_t g = 0; g < kGroups; ++g) p[g] = one, p_prev[g] = zero;
    for (std::size_t m = 0; m < orders; ++m) {
      lane_sums[m] += (w[0] * u[m * kGroups] * p[0] + w[1] * u[m * kGroups + 1] * p[1]) +
                      (w[2] * u[m * kGroups + 2] * p[2] + w[3] * u[m * kGroups + 3] * p[3]);
      for (std::size_t g = 0; g < kGroups; ++g) {
        const Lanes next = a[m] * x[g] * p[g] - b[m] * p_prev[g];
        p_prev[g] = p[g];
        p[g] = next;
      }
    }
  }
  for (std::size_t m = 0; m < count; ++m) {
    double sum = 0;
    for (std::size_t l = 0; l < kLanes; ++l) sum += lane_sums[m][l];
    acc[m] += sum;
  }
}

// The per-order constants of node_moments and the radial kernels.
struct OrderConstants {
  std::vector<double> inv_surface, a, b;
  OrderConstants(const MediumQuantities& q, const std::vector<double>& s_surface,
                 std::size_t count)
      : inv_surface(count), a(count), b(count) {
    for (std::size_t m = 0; m < count; ++m) {
      inv_surface[m] = q.sigma_tr_per_mm > 0 ? 1 / s_surface[m] : 1.0;
      a[m] = (2.0 * m + 1) / (m + 1.0);
      b[m] = m / (m + 1.0);
    }
  }
};

// Σ over items i < n of what body(i, acc) adds to acc (count orders): the items dealt out
// round-robin to the hardware threads (so the bits do not depend on which thread is
// faster), each with its own accumulator, reduced in thread order at the end.
template <class Body>
std::vector<double> summed_over_threads(std::size_t n, std::size_t count, const Body& body,
                                        const std::atomic<bool>* cancel) {
  const std::size_t workers = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::vector<double>> partial(workers, std::vector<double>(count, 0.0));
  parallel_for(
      workers,
      [&](std::size_t worker) {
        for (std::size_t i = worker; i < n; i += workers) {
          if (cancel && cancel->load(std::memory_order_relaxed)) return;
          body(i, partial[worker]);
        }
      },
      cancel);
  std::vector<double> moments(count, 0.0);
  for (const std::vector<double>& part : partial)
    for (std::size_t m = 0; m < count; ++m) moments[m] += part[m];
  return moments;
}

// The nodes in chunks of consecutive ones (callers add them along each chord, so a group's
// lanes are at similar depths).
std::vector<double> all_node_moments(const MediumQuantities& q, double r0,
                                     const OrderConstants& c, const SourceNodes& nodes,
                                     std::size_t count, const std::atomic<bool>* cancel) {
  constexpr std::size_t kChunk = 16 * kLanes;
  const std::size_t n = nodes.radius.size();
  return summed_over_threads(
      (n + kChunk - 1) / kChunk, count,
      [&](std::size_t i, std::vector<double>& acc) {
        node_moments(q, r0, c.inv_surface, c.a, c.b, nodes, i * kChunk,
                     std::min(n, (i + 1) * kChunk), acc);
      },
      cancel);
}

// Depth panels on [0, L]: geometric from `first` near both ends, uniform `width` between.
std::vector<double> chord_edges(double length, double first, double width, bool far_end) {
  std::vector<double> e{0.0, length};
  for (double x = first; x < 0.5 * length; x *= 2) e.push_back(x);
  for (double x = width; x < length; x += width) e.push_back(x);
  if (far_end)
    for (double x = first; x < 0.5 * length; x *= 2) e.push_back(length - x);
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end(),
                      [](double a, double b) { return b - a <= 1e-15 * b; }),
          e.end());
  return e;
}

// The source at depth t of a ray: (r_s, R0 − r_s without cancellation, cos β_s).
struct SourcePoint {
  double radius, depth, cosine;
};
SourcePoint source_point(const Ray& ray, double r0, double t) {
  const double along = r0 - t * ray.cos_t, across = t * ray.sin_t;
  const double r = std::hypot(along, across);
  return {r, (t * (2 * r0 * ray.cos_t - t)) / (r0 + r),
          (ray.mu * along - ray.sin_b * across) / r};
}


}  // namespace

std::vector<double> lit_beam_moments_by_rays(const MediumQuantities& q, double eta,
                                             double radius_mm,
                                             const std::vector<double>& s_surface,
                                             std::size_t count, int refine,
                                             const std::atomic<bool>* cancel) {
  const double r0 = radius_mm, st = q.sigma_t_per_mm;
  const QuadratureRule& gl = gauss_legendre(kDepthNodes);
  const double first = r0 / (2.0 * refine * std::max<std::size_t>(count, 1));
  const double width = std::min(2 / st, 0.5 * r0) / refine;
  SourceNodes nodes;
  for (const Ray& ray : lit_rays(eta, count, refine)) {
    const double length = 2 * r0 * ray.cos_t;
    const double end = std::min(length, kDepthCutoff / st);
    const std::vector<double> edges = chord_edges(end, first, width, end >= length);
    for (std::size_t e = 0; e + 1 < edges.size(); ++e) {
      const double lo = edges[e], hi = edges[e + 1], mid = 0.5 * (lo + hi),
                   half = 0.5 * (hi - lo);
      for (int j = 0; j < kDepthNodes; ++j) {
        const double t = mid + half * gl.node[j];
        const SourcePoint p = source_point(ray, r0, t);
        nodes.add(p.radius, p.depth, ray.weight * half * gl.weight[j] * st * std::exp(-st * t),
                  p.cosine);
      }
    }
  }
  return all_node_moments(q, r0, OrderConstants(q, s_surface, count), nodes, count,
                          cancel);
}

namespace {

// The radial grid: depth edges on [0, d_max], graded geometrically (ratio 2) from
// `first` and uniform of `width` deeper (the depth panels' rule of the rays, in R0 − r).
std::vector<double> depth_edges(double d_max, double first, double width) {
  std::vector<double> e{0.0, d_max};
  for (double x = first; x < d_max; x *= 2) e.push_back(x);
  for (double x = width; x < d_max; x += width) e.push_back(x);
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end(),
                      [](double a, double b) { return b - a <= 1e-15 * b; }),
          e.end());
  return e;
}

// Weights of the interpolatory rule on [lo, hi] ⊂ [−1, 1] through the Gauss nodes x_i of
// [−1, 1]: ℓ_i = Σ_k (2k+1)/2 g_i P_k(x_i) P_k (exact, as ℓ_i P_k has degree < 2n), so
// w_i = Σ_k (2k+1)/2 g_i P_k(x_i) ∫_lo^hi P_k, with ∫ P_k = (P_{k+1} − P_{k−1})/(2k+1).
void sub_interval_weights(const QuadratureRule& gl, double lo, double hi, double* out) {
  const std::size_t n = gl.node.size();
  auto legendre = [n](double x, std::vector<double>& p) {
    p.assign(n + 1, 0.0);
    p[0] = 1;
    p[1] = x;
    for (std::size_t k = 1; k < n; ++k) p[k + 1] = ((2 * k + 1) * x * p[k] - k * p[k - 1]) / (k + 1);
  };
  std::vector<double> pl, ph, pi;
  legendre(lo, pl);
  legendre(hi, ph);
  std::vector<double> integral(n);
  integral[0] = hi - lo;
  for (std::size_t k = 1; k < n; ++k)
    integral[k] = ((ph[k + 1] - ph[k - 1]) - (pl[k + 1] - pl[k - 1])) / (2 * k + 1);
  for (std::size_t i = 0; i < n; ++i) {
    legendre(gl.node[i], pi);
    double w = 0;
    for (std::size_t k = 0; k < n; ++k) w += (k + 0.5) * pi[k] * integral[k];
    out[i] = gl.weight[i] * w;
  }
}

// Where a ray's sources meet the radial panels. The chord crosses the radius r twice, at
// t = t_min ∓ √(r² − r_min²) (t_min = R0 cos θt, r_min = R0 sin θt its deepest point),
// with |dt/dr| = r/√(r² − r_min²): smooth in r on a panel whose distance from r_min is at
// least its width (the Gauss rule's error then ~ (3 + √8)^{−2n}). Those panels take the
// grid's nodes, shared with every other ray: branch 0 (entering, depths [0, d0]) and
// branch 1 (leaving, depths [d1, R0 − r_min]) each use whole panels [lo, hi) and at most
// one panel cut by the depth cutoff, with the weights of the cut part. The rest, around
// the deepest point, is integrated in t (where the integrand is smooth: U_m P_m is a solid
// harmonic times an even function of r) with the ray's own nodes.
struct RayPlan {
  Ray ray;
  double r_min, t_min;
  std::size_t lo[2] = {0, 0}, hi[2] = {0, 0};
  std::size_t cut[2] = {SIZE_MAX, SIZE_MAX};
  double cut_weight[2][kDepthNodes];
};

}  // namespace

std::vector<double> lit_beam_moments(const MediumQuantities& q, double eta,
                                     double radius_mm,
                                     const std::vector<double>& s_surface,
                                     std::size_t count, const std::atomic<bool>* cancel) {
  const double r0 = radius_mm, st = q.sigma_t_per_mm;
  const QuadratureRule& gl = gauss_legendre(kDepthNodes);
  const double t_cut = kDepthCutoff / st;
  const double first = r0 / (2.0 * std::max<std::size_t>(count, 1));
  // Deep panels no wider than R0/16 on small spheres: a ray's own nodes (the costly ones,
  // a division per order) cover only the panels within a width of its deepest point.
  const double width = std::min(2 / st, r0 / 16);
  // Every source is at depth ≤ t ≤ t_cut, and at most R0.
  const std::vector<double> edges = depth_edges(std::min(r0, t_cut), first, width);
  const std::size_t panels = edges.size() - 1;
  std::vector<double> node_depth, node_radius, node_weight;  // the grid's, by depth
  for (std::size_t p = 0; p < panels; ++p) {
    const double mid = 0.5 * (edges[p] + edges[p + 1]), half = 0.5 * (edges[p + 1] - edges[p]);
    for (int j = 0; j < kDepthNodes; ++j) {
      const double d = mid + half * gl.node[j];
      node_depth.push_back(d);
      node_radius.push_back(r0 - d);
      node_weight.push_back(half * gl.weight[j]);
    }
  }
  const OrderConstants c(q, s_surface, count);
  SourceNodes deep;  // the rays' own nodes around their deepest points
  std::vector<RayPlan> plans;
  for (const Ray& ray : lit_rays(eta, count, 1)) {
    RayPlan plan;
    plan.ray = ray;
    plan.r_min = r0 * ray.sin_t;
    plan.t_min = r0 * ray.cos_t;
    const double length = 2 * plan.t_min, end = std::min(length, t_cut);
    // Regular panels: [0, regular), those at least their width above r_min.
    std::size_t regular = 0;
    while (regular < panels && (r0 - edges[regular + 1]) - plan.r_min >=
                                   edges[regular + 1] - edges[regular])
      ++regular;
    const double d_regular = edges[regular];
    const double r_regular = r0 - d_regular;
    const double root = std::sqrt((r_regular - plan.r_min) * (r_regular + plan.r_min));
    // Branch 0: depths [0, d0], d0 the cutoff's depth or the deepest point's.
    const double d0 = end >= plan.t_min ? r0 - plan.r_min : source_point(ray, r0, end).depth;
    plan.lo[0] = 0;
    while (plan.hi[0] < regular && edges[plan.hi[0] + 1] <= d0) ++plan.hi[0];
    if (plan.hi[0] < regular && edges[plan.hi[0]] < d0) {
      plan.cut[0] = plan.hi[0];
      const double lo = edges[plan.hi[0]], hi = edges[plan.hi[0] + 1];
      sub_interval_weights(gl, -1, (2 * d0 - lo - hi) / (hi - lo), plan.cut_weight[0]);
    }
    // Branch 1, when the chord gets past its deepest point: depths [d1, R0 − r_min].
    if (end > plan.t_min) {
      const double d1 = end >= length ? 0.0 : source_point(ray, r0, end).depth;
      plan.hi[1] = regular;
      plan.lo[1] = regular;
      while (plan.lo[1] > 0 && edges[plan.lo[1] - 1] >= d1) --plan.lo[1];
      if (plan.lo[1] > 0 && edges[plan.lo[1]] > d1) {
        plan.cut[1] = plan.lo[1] - 1;
        const double lo = edges[plan.lo[1] - 1], hi = edges[plan.lo[1]];
        sub_interval_weights(gl, (2 * d1 - lo - hi) / (hi - lo), 1, plan.cut_weight[1]);
      }
    }
    // The rest around the deepest point, in t: [t_min − root, min(end, t_min + root)].
    const double ta = d_regular * (2 * r0 - d_regular) / (plan.t_min + root);
    const double tb = std::min(end, plan.t_min + root);
    if (tb > ta) {
      const double step = std::min(1 / st, 0.25 * r0);
      const std::size_t n = static_cast<std::size_t>(std::ceil((tb - ta) / step));
      const double half = 0.5 * (tb - ta) / n;
      for (std::size_t e = 0; e < n; ++e) {
        const double mid = ta + (2 * e + 1) * half;
        for (int j = 0; j < kDepthNodes; ++j) {
          const double t = mid + half * gl.node[j];
          const SourcePoint p = source_point(ray, r0, t);
          deep.add(p.radius, p.depth,
                   ray.weight * half * gl.weight[j] * st * std::exp(-st * t), p.cosine);
        }
      }
    }
    plans.push_back(plan);
  }
  std::vector<double> moments = all_node_moments(q, r0, c, deep, count, cancel);
  // The grid: eight radii at a time (their U_m recurrences side by side), then per radius
  // the Legendre moments of every ray's sources there.
  const std::size_t radii = node_depth.size(), groups = (radii + kLanes - 1) / kLanes;
  const std::vector<double> grid = summed_over_threads(
      groups, count,
      [&](std::size_t g, std::vector<double>& acc) {
        LaneBuffer u_table, sums;
        std::vector<double> w, x;
        const std::size_t i0 = g * kLanes, lanes = std::min(kLanes, radii - i0);
        const std::size_t orders = useful_orders(node_depth[i0], r0, count);
        radial_u(q, r0, c.inv_surface, &node_radius[i0], &node_depth[i0], lanes, orders,
                 u_table);
        sums.resize(orders);
        for (std::size_t l = 0; l < lanes; ++l) {
          const std::size_t i = i0 + l, p = i / kDepthNodes, j = i % kDepthNodes;
          const double r = node_radius[i], d = node_depth[i];
          w.clear();
          x.clear();
          for (const RayPlan& plan : plans) {
            for (int branch = 0; branch < 2; ++branch) {
              double g_w;
              if (p >= plan.lo[branch] && p < plan.hi[branch])
                g_w = node_weight[i];
              else if (p == plan.cut[branch])
                g_w = node_weight[i] / gl.weight[j] * plan.cut_weight[branch][j];
              else
                continue;
              const Ray& ray = plan.ray;
              const double root = std::sqrt((r - plan.r_min) * (r + plan.r_min));
              const double t = branch == 0 ? d * (2 * r0 - d) / (plan.t_min + root)
                                           : plan.t_min + root;
              const double along = r0 - t * ray.cos_t, across = t * ray.sin_t;
              w.push_back(ray.weight * g_w * st * std::exp(-st * t) * r / root);
              x.push_back((ray.mu * along - ray.sin_b * across) / r);
            }
          }
          const std::size_t o = useful_orders(d, r0, count);
          legendre_moments(w, x, o, c.a.data(), c.b.data(), sums.data);
          for (std::size_t m = 0; m < o; ++m) {
            double sum = 0;
            for (std::size_t ll = 0; ll < kLanes; ++ll) sum += sums.data[m][ll];
            acc[m] += u_table.data[m][l] * sum;
          }
        }
      },
      cancel);
  for (std::size_t m = 0; m < count; ++m) moments[m] += grid[m];
  return moments;
}

LitBeamSeries lit_beam_series(const MediumQuantities& q, double eta, double radius_mm,
                              BoundaryModel boundary, double tol_abs,
                              std::size_t max_terms, const std::atomic<bool>* cancel) {
  std::size_t count = std::min<std::size_t>(
      max_terms, 64 + static_cast<std::size_t>(4 * radius_mm / q.z0_mm));
  // A first guess of half the cap or more: the m^{-3.5} tail has not converged there on
  // any case measured (the passes below then go to the cap), so start at the cap.
  if (2 * count >= max_terms) count = max_terms;
  LitBeamSeries out;
  for (int pass = 0;; ++pass) {
    const SurfaceFactors f = surface_factors(q, radius_mm, boundary, count);
    const std::vector<double> moments =
        lit_beam_moments(q, eta, radius_mm, f.s_surface, count, cancel);
    SeriesCoefficients& d = out.d;
    d.c.assign(count, 0.0);
    d.sum = d.order_weighted_sum = 0;
    double envelope = 0;  // max of |d_m| m^3.5 over the last half
    for (std::size_t m = 0; m < count; ++m) {
      d.c[m] = f.total[m] * moments[m];
      d.sum += d.c[m];
      d.order_weighted_sum += m * std::fabs(d.c[m]);
      if (2 * m >= count)
        envelope = std::max(envelope, std::fabs(d.c[m]) * std::pow(double(m), 3.5));
    }
    // Σ_{m ≥ M} 2C m^{−3.5} ≤ 2C M^{−2.5}/2.5 (doubled envelope, |P_m| ≤ 1).
    out.tail_estimate = 2 * envelope * std::pow(double(count), -2.5) / 2.5;
    d.tail_bound = out.tail_estimate;
    d.converged = out.tail_estimate <= tol_abs;
    if (d.converged || count >= max_terms || pass >= 4) return out;
    const double grow =
        std::max(1.5, 1.2 * std::pow(out.tail_estimate / tol_abs, 1 / 2.5));
    count = std::min<std::size_t>(max_terms, static_cast<std::size_t>(count * grow));
    // Each pass costs ~count²: where the estimate asks for 3/4 of the cap or more, a short
    // pass would save at most (4/3)² against the cap and usually falls short of it (the
    // first pass's envelope underestimates), so go to the cap at once.
    if (4 * count >= 3 * max_terms) count = max_terms;
  }
}

std::vector<double> lit_beam_truncation(const LitBeamSeries& series,
                                        const std::vector<double>& angles_deg) {
  const std::vector<double>& d = series.d.c;
  const std::size_t count = d.size();
  constexpr std::size_t kCheckpoints = 8;
  std::vector<double> out(angles_deg.size(), series.tail_estimate);
  if (count < 4 * kCheckpoints) return out;
  std::size_t checkpoint[kCheckpoints];
  for (std::size_t k = 0; k < kCheckpoints; ++k) checkpoint[k] = count / 2 + k * count / (2 * kCheckpoints);
  for (std::size_t i = 0; i < angles_deg.size(); ++i) {
    const double x = std::cos(angles_deg[i] * M_PI / 180);
    double p0 = 1, p1 = x, sum = d[0] + d[1] * x, partial[kCheckpoints];
    std::size_t k = 0;
    for (std::size_t m = 2; m < count; ++m) {
      if (k < kCheckpoints && m == checkpoint[k]) partial[k++] = sum;  // S_m = Σ_{n<m}
      const double p2 = ((2 * m - 1) * x * p1 - (m - 1) * p0) / m;
      p0 = p1;
      p1 = p2;
      sum += d[m] * p2;
    }
    double change = 0;
    for (double s : partial) change = std::max(change, std::fabs(s - sum));
    out[i] = std::min(out[i], 2 * change);
  }
  return out;
}

double flat_beam_exitance(const MediumQuantities& q, double eta, BoundaryModel boundary,
                          double gamma_deg) {
  const double mu = std::sin((90 - gamma_deg) * M_PI / 180);
  const double h = entering_power_density(eta, mu);
  if (!(h > 0)) return 0;
  const double sin_t = std::sqrt(std::max(0.0, 1 - mu * mu)) / eta;
  const double cos_t = std::sqrt(1 - sin_t * sin_t);
  const double k = q.sigma_tr_per_mm, st = q.sigma_t_per_mm, zb = q.zb_mm;
  double total = boundary == BoundaryModel::extrapolated
                     ? 0.5 * st * (1 + std::exp(-2 * k * zb)) / (st + k * cos_t)
                     : st / ((st + k * cos_t) * (1 + k * zb));
  if (boundary == BoundaryModel::extrapolated && q.c_phi != 0) {
    // The flux-and-fluence exitance: c_e times the flux plus c_phi ∫Φ dA, the fluence of
    // each source at depth z = t cos θt and its image, weighted by σt' e^{−σt' t − kz}.
    total = q.c_e * total + q.c_phi * st / (st + k * cos_t) * planar_image_pair_fluence(q);
  }
  return h * q.albedo * total;
}

}  // namespace sss
