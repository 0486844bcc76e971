#include "lighting/distant_light.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <exception>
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
#include "sphere/planar_models.h"
#include "lighting/entering_moments.h"
#include "lighting/kernel_coefficients.h"
#include "lighting/lit_beam.h"

namespace sss {
namespace {

constexpr double kInv4Pi = 0.07957747154594766788;
constexpr double kEps = DBL_EPSILON;
constexpr double kDegree = M_PI / 180;

double sin2_half(double theta) {
  const double s = std::sin(0.5 * theta);
  return s * s;
}

SurfacePoint point_at(double theta) {
  const double h = sin2_half(theta);
  const double c = std::cos(0.5 * theta);
  return {theta, h, c * c};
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

// Jensen's total diffuse reflectance of the half-space per unit α': ½(e^{−k z0} + e^{−k zv});
// with the flux-and-fluence exitance c_e times it plus c_phi ∫Φ dA, the dipole's fluence
// integrated, e^{−k z0}(1 − e^{−2k zb})/(2Dk) (zb e^{−k z0}/D at k = 0).
double half_space_total(const MediumQuantities& q) {
  const double k = q.sigma_tr_per_mm, zv = q.z0_mm + 2 * q.zb_mm;
  const double flux = 0.5 * (std::exp(-k * q.z0_mm) + std::exp(-k * zv));
  if (q.c_phi == 0) return flux;
  return q.c_e * flux + q.c_phi * std::exp(-k * q.z0_mm) * planar_image_pair_fluence(q);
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
      const double total = model.boundary == BoundaryModel::robin
                               ? std::exp(-k * q.z0_mm) / (1 + k * q.zb_mm)
                               : half_space_total(q);
      p.exact[i] = entering_power_density(eta, mu) * q.albedo * total;
    }
  }
}

// A zonal kernel's Funk–Hecke series d_m = a_m e_m (PHYSICS.md §7), cut at the first M
// where Σ_{m ≥ M} |a_m| (|e_m| + δe_m) plus the kernel's own tail is below `tolerance`.
struct LitSeries {
  SeriesCoefficients d;     // d.tail_bound bounds the neglected part
  double moment_error = 0;  // Σ |a_m| δe_m over the orders kept
};

LitSeries funk_hecke_series(const KernelCoefficients& kernel, double eta, double tolerance,
                            const std::atomic<bool>* cancel) {
  const std::size_t n = kernel.a.size();
  const auto e = entering_moments(eta, n, cancel);
  std::vector<double> tail_from(n + 1);
  tail_from[n] = kernel.tail;
  for (std::size_t m = n; m-- > 0;)
    tail_from[m] = tail_from[m + 1] + std::fabs(kernel.a[m]) * (std::fabs(e->value[m]) + e->error[m]);
  std::size_t terms = 1;
  while (terms < n && tail_from[terms] > tolerance) ++terms;
  LitSeries out;
  out.d.tail_bound = tail_from[terms];
  out.d.converged = tail_from[terms] <= tolerance;
  out.d.c.resize(terms);
  for (std::size_t m = 0; m < terms; ++m) {
    out.d.c[m] = kernel.a[m] * e->value[m];
    out.d.sum += out.d.c[m];
    out.d.order_weighted_sum += m * std::fabs(out.d.c[m]);
    out.moment_error += std::fabs(kernel.a[m]) * e->error[m];
  }
  return out;
}

// The lit beam's series (lighting/lit_beam.h): its terms fall like m^{-3.5}, so it is cut
// where the estimated tail is kBeamFloor of the flat surface's peak (unless `tolerance`
// asks for less), after at most LitOptions::beam_max_terms orders.
constexpr double kBeamFloor = 1e-5;
constexpr double kResolvedFraction = 1e-15;

}  // namespace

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
  if (options.model.single_scattering)
    throw std::invalid_argument(
        "single scattering is not computed under the distant light yet (issue #21): it is "
        "a term of the pencil beam's profile only");
  std::vector<LitProfile> out(channels.size());
  // The exact model's quantities (its diffusion coefficient); the dipole columns and
  // `local` keep [JMLH01]'s.
  std::vector<MediumQuantities> dipole_q(channels.size());
  for (std::size_t ch = 0; ch < channels.size(); ++ch) {
    out[ch].quantities = model_quantities(channels[ch], options.model);
    dipole_q[ch] = derive(channels[ch]);
    validate_radius(channels[ch], radius_mm);
    if (ch > 0 && channels[ch].eta != channels[0].eta)
      throw ParameterError("eta", channels[ch].eta,
                           "the same for every channel (" + format_number(channels[0].eta) + ")",
                           "");
  }
  require_in_range("tolerance", options.tolerance, 1e-12, 1e-3, "");
  require_in_range("beam_max_terms", double(options.beam_max_terms), 16.0, 65536.0, "");
  for (double a : angles_deg) require_in_range("angle", a, 0.0, 180.0, "deg");
  if (channels.empty()) return out;
  const double eta = channels[0].eta;
  const std::size_t n = angles_deg.size();

  for (std::size_t ch = 0; ch < out.size(); ++ch) {
    LitProfile& p = out[ch];
    p.radius_mm = radius_mm;
    p.angle_deg = angles_deg;
    p.local.resize(n);
    const double total = dipole_q[ch].albedo * half_space_total(dipole_q[ch]);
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
  // that values above 1e-3 of the maximum meet `tolerance` relatively. The series converge
  // geometrically, so they are cut further, at kResolvedFraction of that peak, which
  // resolves the dark side down to the sums' rounding (~3e-13 of the peak) for a quarter
  // more orders.
  std::vector<double> tol_abs(out.size());
  const bool beam = options.model.source == SourceModel::beam;
  const MomentBound bound(eta);
  const WeightBound weight = [&bound](std::size_t m) { return bound(m); };
  constexpr int kColumns = 3;  // exact, dipole, chord_dipole
  std::vector<LitSeries> series(kColumns * out.size());
  std::vector<LitBeamSeries> beam_series(beam ? out.size() : 0);
  double width = INFINITY;
  std::vector<double> series_tol(out.size());
  for (std::size_t ch = 0; ch < out.size(); ++ch) {
    const MediumQuantities& q = out[ch].quantities;
    const double flat_peak = normal_transmittance(eta) * q.albedo * half_space_total(q);
    const double units = q.albedo * radius_mm * radius_mm * kInv4Pi;
    tol_abs[ch] = options.tolerance * kSignificantFraction * flat_peak;
    series_tol[ch] = std::min(kTailShare * tol_abs[ch], kResolvedFraction * flat_peak) / units;
    if (beam) {  // no free term: the whole series (lighting/lit_beam.h), threaded inside
      // Its terms fall only like m^{-3.5}: the target is at least kBeamFloor of the peak.
      const double beam_tol = std::max(tol_abs[ch], kBeamFloor * flat_peak);
      beam_series[ch] = lit_beam_series(q, eta, radius_mm, options.model.boundary,
                                        kTailShare * beam_tol / units, options.beam_max_terms,
                                        options.cancel);
      series[kColumns * ch].d = beam_series[ch].d;
    }
    width = std::min(width, q.z0_mm / radius_mm);
    require_not_cancelled(options.cancel);
  }
  // The geometric series, one per channel and column, independent: shared out among the
  // hardware threads (O(M) recurrences each, in long double: most of the table's time at
  // R0 = 10⁴ mm). Exceptions (Cancelled) are carried out of the workers.
  std::vector<std::size_t> jobs;
  for (std::size_t j = 0; j < series.size(); ++j)
    if (!(beam && j % kColumns == 0)) jobs.push_back(j);
  std::vector<std::exception_ptr> failed(jobs.size());
  parallel_for(jobs.size(), [&](std::size_t k) {
    const std::size_t j = jobs[k], ch = j / kColumns;
    try {
      const KernelCoefficients a =
          j % kColumns == 0
              ? point_kernel_coefficients(out[ch].quantities, radius_mm, options.model.boundary,
                                          weight, series_tol[ch], options.cancel)
              : dipole_kernel_coefficients(
                    dipole_q[ch], radius_mm, j % kColumns == 1 ? DipoleDistance::sphere : DipoleDistance::chord,
                    weight, series_tol[ch], options.cancel);
      series[j] = funk_hecke_series(a, eta, series_tol[ch], options.cancel);
    } catch (...) {
      failed[k] = std::current_exception();
    }
  }, options.cancel);
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);

  // Every series at every γ at once, near and far sides as in sphere_profile, in one call
  // to the summer.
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
  for (std::size_t j = 0; j < series.size(); ++j) {
    const std::size_t ch = j / kColumns;
    const double units = out[ch].quantities.albedo * radius_mm * radius_mm * kInv4Pi;
    request.channels.push_back(&series[j].d);
    request.scale.push_back(tol_abs[ch] / (options.tolerance * kSignificantFraction) / units);
  }
  CpuSeriesSummer cpu;
  SeriesSummer& sums_on = summer ? *summer : cpu;
  const SeriesSumResult sums = sums_on.sum(request);
  require_not_cancelled(options.cancel);
  // A dipole column where its error bound exceeds `tolerance` of its value (far past the
  // terminator of a large sphere) is integrated in angle space instead, where the kernel
  // is evaluated, not summed, and keeps its relative accuracy at any depth.
  std::vector<char> in_angle_space(n, 0);
  std::vector<double> series_error(series.size());  // absolute, per channel and column
  for (std::size_t ch = 0; ch < out.size(); ++ch) {
    LitProfile& p = out[ch];
    const double units = p.quantities.albedo * radius_mm * radius_mm * kInv4Pi;
    std::vector<double>* column[kColumns] = {&p.exact, &p.dipole, &p.chord_dipole};
    for (int c = 0; c < kColumns; ++c) {
      const std::size_t j = kColumns * ch + c;
      const LitSeries& ls = series[j];
      std::vector<double>& v = *column[c];
      v.assign(n, 0.0);
      for (std::size_t k = 0; k < near_index.size(); ++k) v[near_index[k]] = units * sums.near[j][k];
      for (std::size_t k = 0; k < far_index.size(); ++k) v[far_index[k]] = units * sums.far[j][k];
      const double error = units * (ls.d.tail_bound + sums.rounding_bound[j] + ls.moment_error);
      series_error[j] = error;
      if (c == 0) {
        p.exact_error.resize(n);
        for (std::size_t i = 0; i < n; ++i) p.exact_error[i] = error + 16 * kEps * std::fabs(v[i]);
        if (beam) {  // the rest at each γ, not the uniform Σ|d_m| (lighting/lit_beam.h)
          const std::vector<double> rest = lit_beam_truncation(beam_series[ch], angles_deg);
          for (std::size_t i = 0; i < n; ++i)
            p.exact_error[i] += units * (rest[i] - ls.d.tail_bound);
        }
      } else {
        for (std::size_t i = 0; i < n; ++i)
          if (!(error + 16 * kEps * std::fabs(v[i]) <= options.tolerance * v[i])) in_angle_space[i] = 1;
      }
    }
    p.terms = series[kColumns * ch].d.c.size();
    p.summed_on = sums_on.describe();
  }

  // The dipoles' deep shadow: one set of nodes per γ, shared by every channel and both
  // kernels; the angles are independent, so they are shared out among the hardware threads.
  std::vector<std::size_t> shadow;
  for (std::size_t i = 0; i < n; ++i)
    if (in_angle_space[i]) shadow.push_back(i);
  if (!options.refine_dipole_shadow) {  // the series' value where it is above its bound
    for (std::size_t ch = 0; ch < out.size(); ++ch)
      for (int c = 1; c < kColumns; ++c) {
        std::vector<double>& v = c == 1 ? out[ch].dipole : out[ch].chord_dipole;
        for (std::size_t i : shadow)
          if (!(v[i] > series_error[kColumns * ch + c] + 16 * kEps * std::fabs(v[i])))
            v[i] = 0, ++out[ch].dipole_unrefined;
      }
    shadow.clear();
  }
  const double h_tol = kAzimuthShare * options.tolerance * kSignificantFraction * 2 * M_PI *
                       normal_transmittance(eta);
  auto dipoles_at = [&](std::size_t k) {
    const std::size_t i = shadow[k];
    const ThetaNodes nodes = theta_nodes(eta, angles_deg[i] * kDegree, width, h_tol);
    for (std::size_t ch = 0; ch < out.size(); ++ch) {
      LitProfile& p = out[ch];
      const MediumQuantities& q = dipole_q[ch];
      const double scale = q.albedo * radius_mm * radius_mm;
      p.dipole[i] = scale * integrate_kernel(nodes, [&](const SurfacePoint& sp) {
                              return sphere_dipole(q, radius_mm, sp);
                            }).value;
      p.chord_dipole[i] = scale * integrate_kernel(nodes, [&](const SurfacePoint& sp) {
                                    return chord_dipole(q, radius_mm, sp);
                                  }).value;
    }
  };
  parallel_for(shadow.size(), dipoles_at, options.cancel);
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
