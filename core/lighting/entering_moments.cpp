#include "lighting/entering_moments.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <map>
#include <mutex>

#include "medium.h"
#include "numerics/quadrature.h"
#include "parameter_error.h"
#include "sphere_series.h"

namespace sss {
namespace {

constexpr double kEps = DBL_EPSILON;

// ---- truncated Taylor arithmetic: f(μ0 + x) = Σ_{n ≤ N} c_n x^n ----

using Taylor = std::vector<double>;

Taylor operator*(const Taylor& a, const Taylor& b) {
  Taylor r(a.size(), 0.0);
  for (std::size_t n = 0; n < r.size(); ++n)
    for (std::size_t i = 0; i <= n; ++i) r[n] += a[i] * b[n - i];
  return r;
}
Taylor operator+(Taylor a, const Taylor& b) {
  for (std::size_t n = 0; n < a.size(); ++n) a[n] += b[n];
  return a;
}
Taylor operator*(double k, Taylor a) {
  for (double& c : a) c *= k;
  return a;
}
Taylor reciprocal(const Taylor& a) {  // r_n = −(Σ_{i ≥ 1} a_i r_{n−i})/a_0
  Taylor r(a.size(), 0.0);
  r[0] = 1 / a[0];
  for (std::size_t n = 1; n < r.size(); ++n) {
    double s = 0;
    for (std::size_t i = 1; i <= n; ++i) s += a[i] * r[n - i];
    r[n] = -s * r[0];
  }
  return r;
}
Taylor square_root(const Taylor& a) {  // s_n = (a_n − Σ_{0<i<n} s_i s_{n−i})/(2 s_0), a_0 > 0
  Taylor s(a.size(), 0.0);
  s[0] = std::sqrt(a[0]);
  for (std::size_t n = 1; n < s.size(); ++n) {
    double sum = 0;
    for (std::size_t i = 1; i < n; ++i) sum += s[i] * s[n - i];
    s[n] = (a[n] - sum) / (2 * s[0]);
  }
  return s;
}

// h(μ0 + x) to order `order`, from h(μ) = 2η μ² c (1/(μ + ηc)² + 1/(ημ + c)²),
// c = cos θt = √(η² − 1 + μ²)/η, analytic on [0, 1] for η > 1 (branch points at
// μ = ±i√(η² − 1)); h = μ at η = 1.
Taylor entering_power_taylor(double eta, double mu0, std::size_t order) {
  Taylor m(order + 1, 0.0);
  m[0] = mu0;
  if (order >= 1) m[1] = 1;
  if (eta == 1.0) return m;
  Taylor under = m * m;
  under[0] += eta * eta - 1;
  const Taylor c = (1 / eta) * square_root(under);
  const Taylor rs = reciprocal(m + eta * c), rp = reciprocal(eta * m + c);
  return (2 * eta) * (m * m * c * (rs * rs + rp * rp));
}

// |h^(n)(μ0)| = n! |c_n|.
double derivative_magnitude(const Taylor& t, std::size_t n) {
  double factorial = 1;
  for (std::size_t i = 2; i <= n; ++i) factorial *= static_cast<double>(i);
  return factorial * std::fabs(t[n]);
}

// ∫₀¹ |h^(n)| dt, 16-point Gauss panels graded geometrically towards μ = 0 on the scale of
// the branch points' distance √(η² − 1), where the derivatives peak; half again added for
// the rule's error on a function with sign changes.
double derivative_variation(double eta, std::size_t n) {
  if (eta == 1.0) return n >= 2 ? 0.0 : 1.0;
  const double scale = std::min(1.0, std::sqrt(eta * eta - 1));
  std::vector<double> edges{0.0};
  for (double x = scale / 256; x < 1; x *= 1.5) edges.push_back(x);
  edges.push_back(1.0);
  const QuadratureRule& rule = gauss_legendre(16);
  double v = 0;
  for (std::size_t p = 0; p + 1 < edges.size(); ++p) {
    const double mid = 0.5 * (edges[p] + edges[p + 1]), half = 0.5 * (edges[p + 1] - edges[p]);
    for (std::size_t i = 0; i < rule.node.size(); ++i)
      v += half * rule.weight[i] *
           derivative_magnitude(entering_power_taylor(eta, mid + half * rule.node[i], n), n);
  }
  return 1.5 * v;
}

// P_n(0) for n < count: P_{n+1}(0) = −n/(n+1) P_{n−1}(0).
std::vector<double> legendre_at_zero(std::size_t count) {
  std::vector<double> p(std::max<std::size_t>(count, 2), 0.0);
  p[0] = 1;
  for (std::size_t n = 1; n + 1 < p.size(); ++n) p[n + 1] = -double(n) / double(n + 1) * p[n - 1];
  return p;
}

// ---- low orders: composite Gauss–Legendre after integrating by parts twice ----
//
// Panels short enough that (m + ½)·width ≤ kMomentPhasePerPanel, so a 32-point rule
// integrates each panel's oscillation to rounding (the rule's error on e^{i 12 x} over
// [−1, 1] is ~1e-20; checked against the closed form at η = 1 in tests/core/lighting). P_m
// at the nodes by the forward three-term recurrence, stable on [−1, 1].
constexpr std::size_t kMomentNodesPerPanel = 32;
constexpr double kMomentPhasePerPanel = 24;
constexpr std::size_t kMomentChunk = 64;  // nodes whose recurrences run side by side

std::size_t moment_panels(std::size_t terms) {
  const double panels = std::ceil(0.5 * M_PI * (terms + 0.5) / kMomentPhasePerPanel);
  return std::max<std::size_t>(4, static_cast<std::size_t>(panels));
}

double second_derivative(double eta, double mu) {
  return eta == 1.0 ? 0.0 : 2 * entering_power_taylor(eta, mu, 2)[2];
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
// cancel down to e_m's size (e_m falls like m^-3.5, below the rounding of a direct
// quadrature of h P_m). With the identity of the header, h(0) = 0 and P_{n±1}(1) = 1:
//   ∫₀¹ h P_m = −(G_{m+1} − G_{m−1})/(2m+1),   G_n = ∫₀¹ h' P_n
//             = −[h'(0)(P_{n+1}(0) − P_{n−1}(0)) + F_{n+1} − F_{n−1}]/(2n+1),
// h'(0) = Ft(η, 0) = 0 for η > 1, and h = μ, h' = 1, h'' = 0 at η = 1. e_0, e_1 directly.
// Rounding: the quadrature sums modelled as random walks, 2(√m + 32 + √nodes) roundings
// of the sum of |addends| (measured against long double: at most 21 for m ≤ 1 and below 1
// from m = 10 on, for 5·10^4 nodes); the integration by parts divides F's by
// (2m+1)(2m±1) and adds four of them.
EnteringMoments quadrature_moments(double eta, std::size_t terms, const std::atomic<bool>* cancel) {
  const MomentNodes nodes = moment_nodes(eta, terms);
  std::vector<double> f(terms + 2, 0.0);
  for (std::size_t j0 = 0; j0 < nodes.t.size(); j0 += kMomentChunk) {
    if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
    accumulate_moments(nodes.t.data() + j0, nodes.weight_h2.data() + j0, f.size(), f.data());
  }
  const std::vector<double> p0 = legendre_at_zero(terms + 3);
  const double slope_at_0 = eta == 1.0 ? 1.0 : 0.0;
  std::vector<double> g(terms + 1, 0.0);
  for (std::size_t n = 1; n <= terms; ++n)
    g[n] = -(slope_at_0 * (p0[n + 1] - p0[n - 1]) + f[n + 1] - f[n - 1]) / (2.0 * n + 1);
  EnteringMoments out;
  out.value.assign(terms, 0.0);
  std::vector<double>& e = out.value;
  for (std::size_t j = 0; j < nodes.t.size(); ++j) {
    e[0] += nodes.weight[j];
    if (terms > 1) e[1] += nodes.weight[j] * nodes.t[j];
  }
  for (std::size_t m = 2; m < terms; ++m) e[m] = -2 * M_PI * (g[m + 1] - g[m - 1]) / (2.0 * m + 1);
  const double variation = derivative_variation(eta, 2);
  const double walk_nodes = 32 + std::sqrt(static_cast<double>(nodes.t.size()));
  out.error.resize(terms);
  for (std::size_t m = 0; m < terms; ++m) {
    const double walk = 2 * (std::sqrt(static_cast<double>(m)) + walk_nodes);
    // Plus the last few roundings of e_m itself (all there is at η = 1, where h'' = 0).
    out.error[m] = 4 * kEps * std::fabs(e[m]) +
                   (m < 2 ? kEps * walk * 2 * M_PI * normal_transmittance(eta)
                          : kEps * walk * 2 * M_PI * 4 * variation / ((2.0 * m + 1) * (2.0 * m - 1)));
  }
  return out;
}

// ---- high orders: the endpoint expansion ----

constexpr std::size_t kExpansionDepth = 16;  // K, integrations by parts
// The remainder (2/(2(M0−K)+1))^K ∫|h^(K)| · 2π must be below this at the first order M0
// (e_0 ≈ 2.6: far below its rounding).
constexpr double kRemainderTarget = 1e-20;
constexpr std::size_t kFirstExpansionOrder = 256, kLastExpansionOrder = 16384;

struct MomentTable {
  std::size_t expansion_from = 0;  // M0; 0: no expansion (quadrature for every order)
  std::vector<double> derivative_at_0;  // h^(k)(0), k < K
  double remainder = 0;                 // ∫|h^(K)|, for the per-order remainder bound
  std::shared_ptr<const EnteringMoments> moments;  // with the expansion: the largest yet
  std::map<std::size_t, std::shared_ptr<const EnteringMoments>> by_size;  // without
};

double remainder_bound(const MomentTable& t, std::size_t m) {
  const double x = 2 / (2.0 * (m - kExpansionDepth) + 1);
  return 2 * M_PI * std::pow(x, kExpansionDepth) * t.remainder;
}

// e_m for m in [from, to) by the expansion: levels k = K−1..0 of I_n[h^(k)] on
// n ∈ [from − K − 1, to + K + 1], level K taken as 0; |values| alongside for the rounding.
void expand_moments(const MomentTable& t, std::size_t from, std::size_t to, EnteringMoments& out) {
  const std::size_t lo = from - kExpansionDepth - 1, hi = to + kExpansionDepth + 1;
  const std::vector<double> p0 = legendre_at_zero(hi + 2);
  std::vector<double> level(hi - lo + 1, 0.0), next(level.size(), 0.0);
  std::vector<double> size(level.size(), 0.0), next_size(level.size(), 0.0);
  for (std::size_t k = kExpansionDepth; k-- > 0;) {
    std::swap(level, next);
    std::swap(size, next_size);
    for (std::size_t i = 0; i < level.size(); ++i) {
      const std::size_t n = lo + i;
      const double above = i + 1 < level.size() ? next[i + 1] : 0.0;
      const double below = i > 0 ? next[i - 1] : 0.0;
      const double boundary = -t.derivative_at_0[k] * (p0[n + 1] - p0[n - 1]);
      level[i] = (boundary - above + below) / (2.0 * n + 1);
      size[i] = (std::fabs(boundary) + (i + 1 < level.size() ? next_size[i + 1] : 0.0) +
                 (i > 0 ? next_size[i - 1] : 0.0)) /
                (2.0 * n + 1);
    }
  }
  for (std::size_t m = from; m < to; ++m) {
    out.value[m] = 2 * M_PI * level[m - lo];
    out.error[m] = 2 * M_PI * (kExpansionDepth + 3) * kEps * size[m - lo] + remainder_bound(t, m);
  }
}

MomentTable make_table(double eta, const std::atomic<bool>* cancel) {
  MomentTable t;
  const Taylor at_0 = entering_power_taylor(eta, 0.0, kExpansionDepth);
  for (std::size_t k = 0; k < kExpansionDepth; ++k)
    t.derivative_at_0.push_back(derivative_magnitude(at_0, k) * (at_0[k] < 0 ? -1 : 1));
  t.remainder = derivative_variation(eta, kExpansionDepth);
  for (std::size_t m0 = kFirstExpansionOrder; m0 <= kLastExpansionOrder; m0 *= 2) {
    t.expansion_from = m0;
    if (remainder_bound(t, m0) <= kRemainderTarget) break;
    t.expansion_from = 0;
  }
  if (t.expansion_from > 0)
    t.moments = std::make_shared<const EnteringMoments>(quadrature_moments(eta, t.expansion_from, cancel));
  return t;
}

// The moments of one η up to `terms`, on a ladder of sizes doubling from 64. With the
// expansion every order's value is the same in every size (it depends on orders within K
// of it only), so the largest table serves all. Without (η within ~1e-4 of 1) every order
// comes from a quadrature whose nodes depend on the size: each size is kept by itself, so
// that a request's bits do not depend on what came before.
std::shared_ptr<const EnteringMoments> grow(MomentTable& t, double eta, std::size_t terms,
                                            const std::atomic<bool>* cancel) {
  std::size_t size = 64;
  while (size < terms) size *= 2;
  if (t.expansion_from == 0) {
    auto& kept = t.by_size[size];
    if (!kept) kept = std::make_shared<const EnteringMoments>(quadrature_moments(eta, size, cancel));
    return kept;
  }
  const std::size_t from = t.moments->value.size();
  if (size <= from) return t.moments;
  auto grown = std::make_shared<EnteringMoments>(*t.moments);
  grown->value.resize(size);
  grown->error.resize(size);
  expand_moments(t, from, size, *grown);
  t.moments = grown;
  return t.moments;
}

}  // namespace

double entering_power_density(double eta, double mu) {
  return mu > 0 ? mu * fresnel_transmittance_in(eta, mu) : 0.0;
}

std::shared_ptr<const EnteringMoments> entering_moments(double eta, std::size_t terms,
                                                        const std::atomic<bool>* cancel) {
  static std::mutex mutex;
  static std::map<double, MomentTable> tables;
  std::unique_lock<std::mutex> lock(mutex);
  auto it = tables.find(eta);
  if (it == tables.end()) {
    lock.unlock();
    MomentTable fresh = make_table(eta, cancel);
    lock.lock();
    if (tables.size() >= 8) tables.clear();
    it = tables.emplace(eta, std::move(fresh)).first;
  }
  return grow(it->second, eta, terms, cancel);
}

std::vector<double> entering_power_moments(double eta, std::size_t terms) {
  require_in_range("eta", eta, Domain::kEtaMin, Domain::kEtaMax, "");
  const auto e = entering_moments(eta, terms);
  return std::vector<double>(e->value.begin(), e->value.begin() + static_cast<std::ptrdiff_t>(terms));
}

// ---- the decay bound ----

constexpr std::size_t kBoundDepth = 6;

MomentBound::MomentBound(double eta) : eta_(eta) {
  const Taylor at_0 = entering_power_taylor(eta, 0.0, kBoundDepth);
  for (std::size_t k = 0; k < kBoundDepth; ++k) derivative_at_0_.push_back(derivative_magnitude(at_0, k));
  variation_ = derivative_variation(eta, kBoundDepth);
}

double MomentBound::operator()(std::size_t m) const {
  const double simple = 4 * M_PI * normal_transmittance(eta_) / (2.0 * m + 1);
  if (m < kBoundDepth + 2) return simple;
  // Each level divides by 2n + 1 ≥ 2(m − depth) + 1 and adds |h^(k)(0)| |ΔP_n(0)| with
  // |P_{n±1}(0)| ≤ √(2/(π(n − 1))), n − 1 ≥ m − depth − 1.
  const double denominator = 2.0 * (m - kBoundDepth) + 1;
  const double delta_p = 2 * std::sqrt(2 / (M_PI * double(m - kBoundDepth - 1)));
  double level = variation_;
  for (std::size_t k = kBoundDepth; k-- > 0;)
    level = (derivative_at_0_[k] * delta_p + 2 * level) / denominator;
  return std::min(simple, 2 * M_PI * level);
}

}  // namespace sss
