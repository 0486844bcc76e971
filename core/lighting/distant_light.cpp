#include "lighting/distant_light.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>

#include "dipole.h"
#include "geometry.h"
#include "legendre_sum.h"
#include "numerics/parallel_for.h"
#include "numerics/quadrature.h"
#include "parameter_error.h"
#include "series_summer.h"
#include "sphere_series.h"
#include "sphere/model_series.h"
#include "lighting/lit_beam.h"

namespace sss {
namespace {

constexpr double kInv4Pi = 0.07957747154594766788;
constexpr double kEps = DBL_EPSILON;
constexpr double kDegree = M_PI / 180;

// Ft(η, 1): the Fresnel transmittance at normal incidence, 4η/(1 + η)². h(μ) = μ Ft(η, μ)
// rises monotonically from 0 to this, so its total variation on [0, 1] is Ft(η, 1).
double normal_transmittance(double eta) { return 4 * eta / ((1 + eta) * (1 + eta)); }

double sin2_half(double theta) {
  const double s = std::sin(0.5 * theta);
  return s * s;
}

SurfacePoint point_at(double theta) {
  const double h = sin2_half(theta);
  const double c = std::cos(0.5 * theta);
  return {theta, h, c * c};
}

// ---- Funk–Hecke moments of the entering power (PHYSICS.md §7) ----
//
// e_m = 2π ∫₀¹ h(t) P_m(t) dt, by composite Gauss–Legendre in θ (t = cos θ), where P_m
// oscillates evenly: panels short enough that (m + ½)·width ≤ kMomentPhasePerPanel, so a
// 32-point rule integrates each panel's oscillation to rounding (the rule's error on
// e^{i 12 x} over [−1, 1] is ~1e-20; checked against the closed form at η = 1 in
// tests/core/lighting). P_m(t_j) by the forward three-term recurrence, stable on [−1, 1].
constexpr std::size_t kMomentNodesPerPanel = 32;
constexpr double kMomentPhasePerPanel = 24;
constexpr std::size_t kMomentChunk = 64;  // nodes whose recurrences run side by side

std::size_t moment_panels(std::size_t terms) {
  const double panels = std::ceil(0.5 * M_PI * (terms + 0.5) / kMomentPhasePerPanel);
  return std::max<std::size_t>(4, static_cast<std::size_t>(panels));
}

// h, h' and h'' at once (forward-mode derivatives to second order): the second derivative
// of the entering power density, exactly, for the integration by parts below.
struct Jet {
  double v, d, dd;
};
Jet operator+(Jet a, Jet b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
Jet operator*(Jet a, Jet b) { return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2 * a.d * b.d + a.v * b.dd}; }
Jet operator*(double k, Jet a) { return {k * a.v, k * a.d, k * a.dd}; }
Jet reciprocal(Jet a) {
  const double r = 1 / a.v;
  return {r, -a.d * r * r, (2 * a.d * a.d * r - a.dd) * r * r};
}
Jet square_root(Jet a) {
  const double s = std::sqrt(a.v);
  return {s, a.d / (2 * s), a.dd / (2 * s) - a.d * a.d / (4 * s * a.v)};
}

// h(μ) = μ Ft(η, μ) = 2η μ² cos θt (1/(μ + η cos θt)² + 1/(η μ + cos θt)²), η > 1.
Jet entering_power_jet(double eta, double mu) {
  const Jet m{mu, 1, 0};
  const Jet c = square_root((1 / (eta * eta)) * (Jet{eta * eta - 1, 0, 0} + m * m));
  const Jet s = m + eta * c, p = eta * m + c;
  const Jet rs = reciprocal(s), rp = reciprocal(p);
  return (2 * eta) * (m * m * c * (rs * rs + rp * rp));
}

double second_derivative(double eta, double mu) {
  return eta == 1.0 ? 0.0 : entering_power_jet(eta, mu).dd;
}

// Nodes in θ, t = cos θ, with the weights of ∫₀¹ · dt for h (times 2π) and for h''.
struct MomentNodes {
  std::vector<double> t, weight, weight_h2;
};

MomentNodes moment_nodes(double eta, std::size_t terms) {
  const QuadratureRule& rule = gauss_legendre(kMomentNodesPerPanel);
  const std::size_t panels = moment_panels(terms);
  const double width = 0.5 * M_PI / static_cast<double>(panels);
  MomentNodes nodes;
  for (std::size_t p = 0; p < panels; ++p) {
    const double mid = (p + 0.5) * width;
    for (std::size_t i = 0; i < rule.node.size(); ++i) {
      const double theta = mid + 0.5 * width * rule.node[i];
      const double t = std::cos(theta), dt = 0.5 * width * rule.weight[i] * std::sin(theta);
      nodes.t.push_back(t);
      nodes.weight.push_back(2 * M_PI * dt * entering_power_density(eta, t));
      nodes.weight_h2.push_back(dt * second_derivative(eta, t));
    }
  }
  const std::size_t padded = (nodes.t.size() + kMomentChunk - 1) / kMomentChunk * kMomentChunk;
  nodes.t.resize(padded, 0.0);
  nodes.weight.resize(padded, 0.0);
  nodes.weight_h2.resize(padded, 0.0);
  return nodes;
}

// ∫₀¹ |h''| dt, on a fixed rule (2048 nodes), with 10 % added for its own error: the
// moments' decay bound below uses it.
double second_derivative_variation(double eta) {
  if (eta == 1.0) return 0.0;
  const QuadratureRule& rule = gauss_legendre(kMomentNodesPerPanel);
  constexpr int kPanels = 64;
  double v = 0;
  for (int p = 0; p < kPanels; ++p)
    for (std::size_t i = 0; i < rule.node.size(); ++i) {
      const double mid = (p + 0.5) / kPanels, half = 0.5 / kPanels;
      v += half * rule.weight[i] * std::fabs(second_derivative(eta, mid + half * rule.node[i]));
    }
  return 1.1 * v;
}

// e[m] += Σ_j w_j P_m(t_j) over one chunk of nodes, for m < terms.
__attribute__((target_clones("avx512f", "avx2", "default"))) void accumulate_moments(
    const double* t, const double* w, std::size_t terms, double* e) {
  double p_prev[kMomentChunk], p_cur[kMomentChunk];
  double s0 = 0, s1 = 0;
  for (std::size_t j = 0; j < kMomentChunk; ++j) {
    p_prev[j] = 1;
    p_cur[j] = t[j];
    s0 += w[j];
    s1 += w[j] * t[j];
  }
  e[0] += s0;
  if (terms > 1) e[1] += s1;
  for (std::size_t m = 2; m < terms; ++m) {
    // P_m = ((2m − 1) t P_{m−1} − (m − 1) P_{m−2})/m
    const double a = (2.0 * m - 1) / m, b = (m - 1.0) / m;
    double sum = 0;
#pragma omp simd reduction(+ : sum)
    for (std::size_t j = 0; j < kMomentChunk; ++j) {
      const double p_next = a * t[j] * p_cur[j] - b * p_prev[j];
      p_prev[j] = p_cur[j];
      p_cur[j] = p_next;
      sum += w[j] * p_next;
    }
    e[m] += sum;
  }
}

// e_m by integrating by parts twice, which leaves moments F_n = ∫₀¹ h'' P_n dt that do not
// cancel down to e_m's size (e_m falls like m^-3.5, to 1e-14 by m ~ 10³, below the
// rounding of a direct quadrature of h P_m). With (2n+1) P_n = P'_{n+1} − P'_{n−1}, h(0) = 0
// and P_{n±1}(1) = 1:
//   ∫₀¹ h P_m = −(G_{m+1} − G_{m−1})/(2m+1),   G_n = ∫₀¹ h' P_n
//             = −[h'(0)(P_{n+1}(0) − P_{n−1}(0)) + F_{n+1} − F_{n−1}]/(2n+1),
// h'(0) = Ft(η, 0) = 0 for η > 1, and h = μ, h' = 1, h'' = 0 at η = 1 (a closed form then).
// e_0 and e_1 directly. Checked between chunks: a metre-sized sphere needs 10^5 orders on
// 10^5 nodes (seconds).
std::vector<double> compute_moments(double eta, std::size_t terms,
                                    const std::atomic<bool>* cancel) {
  const MomentNodes nodes = moment_nodes(eta, terms);
  std::vector<double> f(terms + 2, 0.0);
  for (std::size_t j0 = 0; j0 < nodes.t.size(); j0 += kMomentChunk) {
    if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
    accumulate_moments(nodes.t.data() + j0, nodes.weight_h2.data() + j0, f.size(), f.data());
  }
  std::vector<double> p0(terms + 3, 0.0);  // P_n(0): P_{n+1}(0) = −n/(n+1) P_{n−1}(0)
  p0[0] = 1;
  for (std::size_t n = 1; n + 1 < p0.size(); ++n) p0[n + 1] = -double(n) / double(n + 1) * p0[n - 1];
  const double slope_at_0 = eta == 1.0 ? 1.0 : 0.0;
  std::vector<double> g(terms + 1, 0.0);
  for (std::size_t n = 1; n <= terms; ++n)
    g[n] = -(slope_at_0 * (p0[n + 1] - p0[n - 1]) + f[n + 1] - f[n - 1]) / (2.0 * n + 1);
  std::vector<double> e(terms, 0.0);
  for (std::size_t j = 0; j < nodes.t.size(); ++j) {
    e[0] += nodes.weight[j];
    if (terms > 1) e[1] += nodes.weight[j] * nodes.t[j];
  }
  for (std::size_t m = 2; m < terms; ++m) e[m] = -2 * M_PI * (g[m + 1] - g[m - 1]) / (2.0 * m + 1);
  return e;
}

// Rounding of e_m. The quadrature sums (of h P_m for m < 2, of h'' P_n for the rest) are
// modelled as random walks, 2(√m + 32 + √nodes) roundings of the sum of |addends|
// (measured against long double: at most 21 for m ≤ 1 and below 1 from m = 10 on, for
// 5·10^4 nodes); the integration by parts divides F's by (2m+1)(2m±1) and adds four of them.
double moment_rounding(std::size_t m, std::size_t nodes, double eta, double variation) {
  const double walk = 2 * (std::sqrt(static_cast<double>(m)) + 32 + std::sqrt(static_cast<double>(nodes)));
  if (m < 2) return kEps * walk * 2 * M_PI * normal_transmittance(eta);
  return kEps * walk * 2 * M_PI * 4 * variation / ((2.0 * m + 1) * (2.0 * m - 1));
}

// The moments depend on η alone: kept for the last few η. They are computed for a number
// of orders rounded up on a fixed ladder (steps of a quarter, at most 25 % more orders and
// 56 % more work), and the same request always gets the same set:
// a result does not depend on what was computed before it (a larger set, on other nodes,
// differs in the last bits).
std::shared_ptr<const std::vector<double>> moments(double eta, std::size_t terms,
                                                   const std::atomic<bool>* cancel = nullptr) {
  std::size_t size = 64;
  while (size < terms) size += std::max<std::size_t>(64, size / 4);
  static std::mutex mutex;
  static std::map<std::pair<double, std::size_t>, std::shared_ptr<const std::vector<double>>> cache;
  const auto key = std::make_pair(eta, size);
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  auto e = std::make_shared<const std::vector<double>>(compute_moments(eta, size, cancel));
  std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() >= 16) cache.clear();
  cache[key] = e;
  return e;
}

// ---- the peaked parts in angle space ----
//
// B_K(γ) = α' R0² ∫ K(θ) H(γ, θ) sin θ dθ, H(γ, θ) = ∫₀^{2π} h(cos γ cos θ + sin γ sin θ cos φ) dφ,
// θ, φ the position of the entry point about the exit point. H vanishes unless
// |γ − θ| < 90°, and has kinks where the clamp begins (θ = |90° − γ|) and ends
// (θ = 90° + γ): panel breaks there, panels graded geometrically towards each break and
// towards the kernel's peak at θ = 0. 15-point Gauss–Kronrod panels in θ; in φ, adaptive
// Gauss–Kronrod on [0, φ0], cos φ0 = −cot γ cot θ.

// Shares of the absolute accuracy target (tolerance × 1e-3 of the peak): the correction
// series' truncation and each H, relative to its scale 2π Ft(η, 1), a tenth.
constexpr double kTailShare = 0.5;
constexpr double kAzimuthShare = 0.1;
constexpr double kSignificantFraction = 1e-3;  // the contract's "where B ≥ 1e-3 of the peak"
constexpr int kAzimuthMaxDepth = 12;

using QuadratureValue = KernelIntegral;

// 2 ∫_a^b h(A + B cos φ) dφ, bisected until QUADPACK's estimate is below tol (at most
// 2^12 panels deep). The nodes' cosines by angle addition, from the 8 distinct |half·x_i|.
void adaptive_kronrod_cosine(double eta, double A, double B, double a, double b, double tol,
                             int depth, QuadratureValue& out) {
  const KronrodRule& rule = gauss_kronrod_15();
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  const double cos_mid = std::cos(mid), sin_mid = std::sin(mid);
  double f[15];
  for (int i = 0; i < 8; ++i) {  // node[i] = −node[14 − i] ≤ 0
    const double offset = half * rule.node[14 - i];
    const double c = std::cos(offset), s = std::sin(offset);
    f[i] = 2 * entering_power_density(eta, A + B * (cos_mid * c + sin_mid * s));
    f[14 - i] = 2 * entering_power_density(eta, A + B * (cos_mid * c - sin_mid * s));
  }
  const PanelEstimate panel = kronrod_panel(f, half);
  if (panel.error <= tol || depth >= kAzimuthMaxDepth) {
    out.value += panel.value;
    out.error += panel.error;
    return;
  }
  adaptive_kronrod_cosine(eta, A, B, a, mid, 0.5 * tol, depth + 1, out);
  adaptive_kronrod_cosine(eta, A, B, mid, b, 0.5 * tol, depth + 1, out);
}

// The whole circle lit: h(A + B cos φ) is smooth and periodic, where the trapezoid rule
// converges geometrically; nodes kπ/n doubling from n = 4 to 64 reuse the previous ones,
// and |T_2n − T_n| (far above T_2n's own error) is the estimate. Returns false if 64 do
// not reach tol.
constexpr int kTrapezoidMax = 64;

bool azimuth_trapezoid(double eta, double A, double B, double tol, QuadratureValue& out) {
  static const std::vector<double> cosine = [] {
    std::vector<double> c(kTrapezoidMax + 1);
    for (int k = 0; k <= kTrapezoidMax; ++k) c[k] = std::cos(M_PI * k / kTrapezoidMax);
    return c;
  }();
  auto f = [&](int k) { return entering_power_density(eta, A + B * cosine[k]); };
  double sum = 0.5 * (f(0) + f(kTrapezoidMax));
  int stride = kTrapezoidMax / 4;
  for (int k = stride; k < kTrapezoidMax; k += stride) sum += f(k);
  double previous = 2 * M_PI / 4 * sum;  // 2 ∫₀^π = (2π/n) Σ'
  for (int n = 8; n <= kTrapezoidMax; n *= 2) {
    stride /= 2;
    for (int k = stride; k < kTrapezoidMax; k += 2 * stride) sum += f(k);
    const double current = 2 * M_PI / n * sum;
    const double error = std::fabs(current - previous);
    if (error <= tol) {
      out.value = current;
      out.error = error;
      return true;
    }
    previous = current;
  }
  return false;
}

// H = 2 ∫₀^{φ0} h(A + B cos φ) dφ with A = cos γ cos θ, B = sin γ sin θ.
QuadratureValue azimuth_integral(double eta, double gamma, double theta, double tol) {
  const double A = std::cos(gamma) * std::cos(theta), B = std::sin(gamma) * std::sin(theta);
  QuadratureValue out;
  if (A + B <= 0) return out;  // the whole circle is unlit
  if (B <= 0) {
    out.value = 2 * M_PI * entering_power_density(eta, A);
    return out;
  }
  if (A - B >= 0) {  // the whole circle is lit
    if (azimuth_trapezoid(eta, A, B, tol, out)) return out;
    adaptive_kronrod_cosine(eta, A, B, 0, M_PI, tol, 0, out);
    return out;
  }
  // Part lit: φ ∈ [0, φ0], cos φ0 = −A/B; the nodes' cosines by angle addition from the
  // panel's midpoint (8 sincos for 15 nodes).
  adaptive_kronrod_cosine(eta, A, B, 0, std::acos(-A / B), tol, 0, out);
  return out;
}

// Breaks at a and b, panels halving towards a down to da and towards b down to db, none
// wider than kMaxPanel (so that the Kronrod–Gauss difference stays a useful estimate);
// appends the edges after a.
constexpr double kMaxPanel = M_PI / 16;

void graded_edges(double a, double b, double da, double db, std::vector<double>& edges) {
  const double half = 0.5 * (b - a);
  std::vector<double> inner;  // increasing, from a (exclusive) to b (inclusive)
  std::vector<double> left;
  for (double d = half; d > da && d > 0; d *= 0.5) left.push_back(a + 0.5 * d);
  inner.assign(left.rbegin(), left.rend());
  inner.push_back(a + half);
  for (double d = half; d > db && d > 0; d *= 0.5) inner.push_back(b - 0.5 * d);
  inner.push_back(b);
  double previous = a;
  for (double edge : inner) {
    const double pieces = std::ceil((edge - previous) / kMaxPanel);
    for (double k = 1; k < pieces; ++k) edges.push_back(previous + (edge - previous) * k / pieces);
    edges.push_back(edge);
    previous = edge;
  }
}

// Finest panel near a break: the kernel's angular width near the peak, kBreakPanel rad
// elsewhere. H is like |θ − θk|^{3/2} (η = 1) or smoother there, and QUADPACK's estimate
// of the innermost panel covers it; 1e-2 rad keeps a constant kernel's integral within
// 1e-11 at η = 1 (tests) and costs a quarter less than 1e-3 (0.1 rad does not hold it).
constexpr double kBreakPanel = 1e-2;

double break_resolution(double theta_break, double width) {
  return std::min(kBreakPanel, 0.25 * std::max(width, theta_break));
}

// The θ nodes of one γ: 15 per Kronrod panel, in panel order.
struct ThetaNodes {
  std::vector<SurfacePoint> point;
  std::vector<double> lit;        // sin θ · H(γ, θ)
  std::vector<double> lit_error;  // sin θ · (error of H), times the Kronrod weight · half
  std::vector<double> half;       // per panel
};

ThetaNodes theta_nodes(double eta, double gamma, double width, double h_tol) {
  // The circle of entry points at θ is lit somewhere for |γ − θ| < 90° and everywhere for
  // γ + θ < 90° or γ + θ > 270°: breaks at the ends and where the clamp starts or stops.
  const double lo = std::max(0.0, gamma - 0.5 * M_PI), hi = std::min(M_PI, gamma + 0.5 * M_PI);
  std::vector<double> breaks = {lo, hi};
  for (double kink : {0.5 * M_PI - gamma, 1.5 * M_PI - gamma})
    if (kink > lo && kink < hi) breaks.push_back(kink);
  std::sort(breaks.begin(), breaks.end());
  std::vector<double> edges = {lo};
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const double a = breaks[i], b = breaks[i + 1];
    if (!(b > a)) continue;
    // The peak at θ = 0 needs the kernel's width; the end at π is smooth.
    const double da = a == 0 ? 0.25 * width : break_resolution(a, width);
    const double db = b == M_PI ? b - a : break_resolution(b, width);
    graded_edges(a, b, da, db, edges);
  }
  const KronrodRule& rule = gauss_kronrod_15();
  ThetaNodes nodes;
  for (std::size_t p = 0; p + 1 < edges.size(); ++p) {
    const double a = edges[p], b = edges[p + 1];
    if (!(b > a)) continue;
    const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    nodes.half.push_back(half);
    for (int i = 0; i < 15; ++i) {
      const double theta = mid + half * rule.node[i];
      const QuadratureValue H = azimuth_integral(eta, gamma, theta, h_tol);
      const double s = std::sin(theta);
      nodes.point.push_back(point_at(theta));
      nodes.lit.push_back(s * H.value);
      nodes.lit_error.push_back(s * H.error * half * rule.kronrod_weight[i]);
    }
  }
  return nodes;
}

// One kernel integrated over the nodes of one γ: value, and QUADPACK's estimate of each
// panel plus the azimuthal errors, as the quadrature error estimate.
template <class Kernel>
QuadratureValue integrate_kernel(const ThetaNodes& nodes, const Kernel& kernel) {
  QuadratureValue out;
  double f[15];
  for (std::size_t p = 0; p < nodes.half.size(); ++p) {
    for (int i = 0; i < 15; ++i) {
      const std::size_t j = 15 * p + i;
      const double k = kernel(nodes.point[j]);
      f[i] = nodes.lit[j] * k;
      out.error += nodes.lit_error[j] * k;
    }
    const PanelEstimate panel = kronrod_panel(f, nodes.half[p]);
    out.value += panel.value;
    out.error += panel.error;
  }
  // Rounding of the sum itself: one per panel, relative to the value (all terms ≥ 0).
  out.error += kEps * static_cast<double>(nodes.half.size()) * out.value;
  return out;
}

// Jensen's total diffuse reflectance of the half-space per unit α': ½(e^{−k z0} + e^{−k zv}).
double half_space_total(const MediumQuantities& q) {
  const double k = q.sigma_tr_per_mm, zv = q.z0_mm + 2 * q.zb_mm;
  return 0.5 * (std::exp(-k * q.z0_mm) + std::exp(-k * zv));
}

// The correction series' Funk–Hecke coefficients d_m = c_m e_m, truncated where the
// remaining tail, bounded with the moments' decay (compute_moments' integration by parts,
// |P| ≤ 1, h increasing so ∫|h'| = Ft(η, 1)), is below tol_abs (in B/E0).
struct CorrectionSeries {
  SeriesCoefficients d;  // d_m in .c; .tail_bound bounds the neglected part
  double moment_error = 0;  // bound on Σ c_m |δe_m|, the moments' rounding
};

CorrectionSeries correction_series(const MediumQuantities& q, double eta, double radius,
                                   BoundaryModel boundary, double tol_abs,
                                   const std::atomic<bool>* cancel) {
  const double scale = q.albedo * radius * radius * kInv4Pi;  // B/E0 per unit of Σ d_m P_m
  const double ft1 = normal_transmittance(eta);
  const SphereGeometry g = sphere_geometry(q, radius);
  // Without the 1/(2m+1) of the moments' bound first, then trimmed with it.
  const double c_tol = tol_abs / (scale * 4 * M_PI * ft1);
  const SeriesCoefficients c =
      boundary == BoundaryModel::robin
          ? robin_point_coefficients(q, radius, c_tol, std::size_t{1} << 26, cancel)
          : sphere_series_coefficients(q, g, c_tol, std::size_t{1} << 26, cancel);
  // |e_m| ≤ 4π Ft(η,1)/(2m+1) (one integration by parts), and from the second one
  // |e_m| ≤ 2π (4|h'(0)| + 4 ∫|h''|)/((2m+1)(2m−1)): the smaller of the two.
  const double variation = second_derivative_variation(eta);
  const double slope_at_0 = eta == 1.0 ? 1.0 : 0.0;
  auto moment_bound = [&](std::size_t m) {
    const double first = 4 * M_PI * ft1 / (2.0 * m + 1);
    if (m < 1) return first;
    return std::min(first, 2 * M_PI * 4 * (slope_at_0 + variation) / ((2.0 * m + 1) * (2.0 * m - 1)));
  };
  const std::size_t computed = c.c.size();
  std::vector<double> tail_from(computed + 1);
  tail_from[computed] = c.tail_bound * moment_bound(computed);
  for (std::size_t m = computed; m-- > 0;)
    tail_from[m] = tail_from[m + 1] + std::fabs(c.c[m]) * moment_bound(m);
  std::size_t terms = 1;
  while (terms < computed && scale * tail_from[terms] > tol_abs) ++terms;
  CorrectionSeries out;
  out.d.tail_bound = tail_from[terms];
  out.d.converged = c.converged;
  const auto e = moments(eta, terms, cancel);
  const std::size_t nodes = kMomentNodesPerPanel * moment_panels(e->size());
  out.d.c.resize(terms);
  for (std::size_t m = 0; m < terms; ++m) {
    out.d.c[m] = c.c[m] * (*e)[m];
    out.d.sum += out.d.c[m];
    out.moment_error += moment_rounding(m, nodes, eta, variation) * std::fabs(c.c[m]);
  }
  return out;
}

void require_not_cancelled(const std::atomic<bool>* cancel) {
  if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
}

// The flat surface under the other models: h(cos γ) α' T, T the total flux out per unit
// strength (point/robin e^{−k z0}/(1 + k zb); the beams in lighting/lit_beam.h).
void flat_model_exitance(const SphereModel& model, double eta, LitProfile& p) {
  const MediumQuantities& q = p.quantities;
  for (std::size_t i = 0; i < p.angle_deg.size(); ++i) {
    if (model.source == SourceModel::beam) {
      p.exact[i] = flat_beam_exitance(q, eta, model.boundary, p.angle_deg[i]);
    } else {
      const double mu = std::sin((90 - p.angle_deg[i]) * kDegree);
      const double k = q.sigma_tr_per_mm;
      p.exact[i] = entering_power_density(eta, mu) * q.albedo * std::exp(-k * q.z0_mm) /
                   (1 + k * q.zb_mm);
    }
  }
}

// The lit beam's series (lighting/lit_beam.h): its terms fall like m^{-3.5}, so it is cut
// where the estimated tail is kBeamFloor of the flat surface's peak (unless `tolerance`
// asks for less), after at most kMaxBeamTerms orders (the cost grows like M²).
constexpr double kBeamFloor = 1e-5;
constexpr std::size_t kMaxBeamTerms = 1024;

}  // namespace

double fresnel_transmittance_in(double eta, double mu) {
  if (!(mu > 0)) return 0.0;
  if (eta == 1.0) return 1.0;
  mu = std::min(mu, 1.0);
  // cos θt from Snell, sin θt = sin θi/η; 1 − r² = 4ab/(a + b)² for r = (a − b)/(a + b),
  // so no cancellation near normal incidence or grazing.
  const double cos_t = std::sqrt(1 - (1 - mu * mu) / (eta * eta));
  const double s = mu + eta * cos_t, p = eta * mu + cos_t;
  return 2 * eta * mu * cos_t * (1 / (s * s) + 1 / (p * p));
}

double entering_power_density(double eta, double mu) {
  return mu > 0 ? mu * fresnel_transmittance_in(eta, mu) : 0.0;
}

std::vector<double> entering_power_moments(double eta, std::size_t terms) {
  require_in_range("eta", eta, Domain::kEtaMin, Domain::kEtaMax, "");
  const auto e = moments(eta, terms);
  return std::vector<double>(e->begin(), e->begin() + static_cast<std::ptrdiff_t>(terms));
}

KernelIntegral lit_kernel_integral(const std::function<double(double theta_rad)>& kernel,
                                   double eta, double gamma_deg, double width_rad,
                                   double tolerance) {
  require_in_range("eta", eta, Domain::kEtaMin, Domain::kEtaMax, "");
  require_in_range("angle", gamma_deg, 0.0, 180.0, "deg");
  const double h_tol = kAzimuthShare * tolerance * 2 * M_PI * normal_transmittance(eta);
  const auto nodes = theta_nodes(eta, gamma_deg * kDegree, width_rad, h_tol);
  return integrate_kernel(nodes, [&](const SurfacePoint& p) { return kernel(p.theta); });
}

std::vector<LitProfile> lit_profiles(const std::vector<Medium>& channels, double radius_mm,
                                     const std::vector<double>& angles_deg,
                                     const LitOptions& options, SeriesSummer* summer) {
  std::vector<LitProfile> out(channels.size());
  for (std::size_t ch = 0; ch < channels.size(); ++ch) {
    out[ch].quantities = derive(channels[ch]);
    validate_radius(channels[ch], radius_mm);
    if (ch > 0 && channels[ch].eta != channels[0].eta)
      throw ParameterError("eta", channels[ch].eta,
                           "the same for every channel (" + format_number(channels[0].eta) + ")",
                           "");
  }
  require_in_range("tolerance", options.tolerance, 1e-12, 1e-3, "");
  for (double a : angles_deg) require_in_range("angle", a, 0.0, 180.0, "deg");
  if (channels.empty()) return out;
  const double eta = channels[0].eta;
  const std::size_t n = angles_deg.size();

  for (LitProfile& p : out) {
    p.radius_mm = radius_mm;
    p.angle_deg = angles_deg;
    p.local.resize(n);
    const double total = p.quantities.albedo * half_space_total(p.quantities);
    for (std::size_t i = 0; i < n; ++i) {
      // cos γ as sin(90° − γ): exactly 0 at the terminator, and accurate near it.
      const double mu = std::sin((90 - angles_deg[i]) * kDegree);
      p.local[i] = entering_power_density(eta, mu) * total;
    }
  }
  if (std::isinf(radius_mm)) {  // the flat surface: no spread changes the exitance
    for (LitProfile& p : out) {
      p.exact = p.dipole = p.chord_dipole = p.local;
      if (options.model != SphereModel{}) flat_model_exitance(options.model, eta, p);
      p.exact_error.resize(n);
      for (std::size_t i = 0; i < n; ++i) p.exact_error[i] = 16 * kEps * p.exact[i];
      p.peak = *std::max_element(p.exact.begin(), p.exact.end());
      if (n == 0 || options.model == SphereModel{})
        p.peak = normal_transmittance(eta) * p.quantities.albedo * half_space_total(p.quantities);
    }
    return out;
  }

  // Absolute accuracy target per channel: tolerance × 1e-3 of the flat-surface peak, so
  // that values above 1e-3 of the maximum meet `tolerance` relatively.
  std::vector<double> tol_abs(out.size());
  const bool beam = options.model.source == SourceModel::beam;
  std::vector<CorrectionSeries> corrections;
  std::vector<SphereGeometry> geometry;
  double width = INFINITY;
  for (std::size_t ch = 0; ch < out.size(); ++ch) {
    const MediumQuantities& q = out[ch].quantities;
    tol_abs[ch] = options.tolerance * kSignificantFraction * normal_transmittance(eta) *
                  q.albedo * half_space_total(q);
    if (beam) {  // no free term: the whole series (lighting/lit_beam.h)
      const double units = q.albedo * radius_mm * radius_mm * kInv4Pi;
      CorrectionSeries cs;
      // Its terms fall only like m^{-3.5}: the target is at least kBeamFloor of the peak.
      const double beam_tol = std::max(tol_abs[ch], kBeamFloor * tol_abs[ch] /
                                                        (options.tolerance * kSignificantFraction));
      cs.d = lit_beam_series(q, eta, radius_mm, options.model.boundary,
                             kTailShare * beam_tol / units, kMaxBeamTerms, options.cancel)
                 .d;
      corrections.push_back(std::move(cs));
    } else {
      corrections.push_back(correction_series(q, eta, radius_mm, options.model.boundary,
                                              kTailShare * tol_abs[ch], options.cancel));
    }
    geometry.push_back(sphere_geometry(q, radius_mm));
    width = std::min(width, q.z0_mm / radius_mm);
    require_not_cancelled(options.cancel);
  }

  // The correction series at every γ at once, near and far sides as in sphere_profile,
  // all channels in one call to the summer.
  SeriesSumRequest request;
  std::vector<std::size_t> near_index, far_index;
  for (std::size_t i = 0; i < n; ++i) {
    const double g = angles_deg[i] * kDegree;
    if (angles_deg[i] <= 90) {
      request.u_near.push_back(2 * sin2_half(g));
      near_index.push_back(i);
    } else {
      const double c = std::cos(0.5 * g);
      request.u_far.push_back(2 * c * c);
      far_index.push_back(i);
    }
  }
  for (std::size_t ch = 0; ch < out.size(); ++ch) {
    request.channels.push_back(&corrections[ch].d);
    const double units = out[ch].quantities.albedo * radius_mm * radius_mm * kInv4Pi;
    request.scale.push_back(tol_abs[ch] / (options.tolerance * kSignificantFraction) / units);
  }
  CpuSeriesSummer cpu;
  SeriesSummer& sums_on = summer ? *summer : cpu;
  const SeriesSumResult sums = sums_on.sum(request);
  require_not_cancelled(options.cancel);
  for (std::size_t ch = 0; ch < out.size(); ++ch) {
    LitProfile& p = out[ch];
    const CorrectionSeries& cs = corrections[ch];
    const double units = p.quantities.albedo * radius_mm * radius_mm * kInv4Pi;
    p.exact.assign(n, 0.0);
    p.exact_error.assign(
        n, units * (cs.d.tail_bound + sums.rounding_bound[ch] + cs.moment_error));
    for (std::size_t j = 0; j < near_index.size(); ++j)
      p.exact[near_index[j]] = units * sums.near[ch][j];
    for (std::size_t j = 0; j < far_index.size(); ++j)
      p.exact[far_index[j]] = units * sums.far[ch][j];
    p.dipole.assign(n, 0.0);
    p.chord_dipole.assign(n, 0.0);
    p.terms = cs.d.c.size();
    p.summed_on = sums_on.describe();
  }

  // The peaked parts: one set of nodes per γ, shared by every channel and kernel; the
  // angles are independent, so they are shared out among the hardware threads.
  const double h_tol = kAzimuthShare * options.tolerance * kSignificantFraction * 2 * M_PI *
                       normal_transmittance(eta);
  auto peaked_at = [&](std::size_t i) {
    const ThetaNodes nodes = theta_nodes(eta, angles_deg[i] * kDegree, width, h_tol);
    for (std::size_t ch = 0; ch < out.size(); ++ch) {
      LitProfile& p = out[ch];
      const MediumQuantities& q = p.quantities;
      const double scale = q.albedo * radius_mm * radius_mm;
      if (!beam) {  // the beam's series is whole: no free term (lighting/lit_beam.h)
        const QuadratureValue free = integrate_kernel(nodes, [&](const SurfacePoint& sp) {
          return kInv4Pi * point_free_term(q, geometry[ch], options.model.boundary, sp);
        });
        p.exact[i] += scale * free.value;
        p.exact_error[i] += scale * free.error;
      }
      const QuadratureValue dip = integrate_kernel(
          nodes, [&](const SurfacePoint& sp) { return sphere_dipole(q, radius_mm, sp); });
      const QuadratureValue chord = integrate_kernel(
          nodes, [&](const SurfacePoint& sp) { return chord_dipole(q, radius_mm, sp); });
      p.exact_error[i] += 16 * kEps * std::fabs(p.exact[i]);
      p.dipole[i] = scale * dip.value;
      p.chord_dipole[i] = scale * chord.value;
    }
  };
  parallel_for(n, peaked_at, options.cancel);
  for (LitProfile& p : out) {
    p.peak = 0;
    for (double b : p.exact) p.peak = std::max(p.peak, b);
  }
  return out;
}

LitProfile lit_profile(const Medium& medium, double radius_mm,
                       const std::vector<double>& angles_deg, const LitOptions& options) {
  return lit_profiles({medium}, radius_mm, angles_deg, options).front();
}

std::vector<double> lit_table_angles_deg(const std::vector<Medium>& channels,
                                         double radius_mm, std::size_t base) {
  base = std::max<std::size_t>(base, 2);
  std::vector<double> angles;
  for (std::size_t i = 0; i < base; ++i) angles.push_back(180.0 * i / (base - 1));
  if (!std::isinf(radius_mm)) {
    // Around the terminator B changes on the scale of the dipole's depth, (z0 + 2zb)/R0.
    double width_deg = 180;
    for (const Medium& m : channels) {
      const MediumQuantities q = derive(m);
      width_deg = std::min(width_deg, (q.z0_mm + 2 * q.zb_mm) / radius_mm / kDegree);
    }
    constexpr int kTerminatorSamples = 48;
    const double span = std::min(30.0, 8 * width_deg);
    for (int i = -kTerminatorSamples; i <= kTerminatorSamples; ++i) {
      const double x = static_cast<double>(i) / kTerminatorSamples;
      angles.push_back(90 + span * x * std::fabs(x));  // denser at 90°
    }
  }
  std::sort(angles.begin(), angles.end());
  angles.erase(std::unique(angles.begin(), angles.end(),
                           [](double a, double b) { return std::fabs(a - b) < 1e-12; }),
               angles.end());
  return angles;
}

}  // namespace sss
