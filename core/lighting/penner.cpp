#include "lighting/penner.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include "dipole.h"
#include "lighting/distant_light.h"
#include "numerics/quadrature.h"
#include "parameter_error.h"

namespace sss {
namespace {

constexpr double kDegree = M_PI / 180;

// The ring integrals by globally adaptive 15-point Gauss–Kronrod (QUADPACK's qag
// strategy): start from given panels, bisect the one with the largest error estimate
// (kronrod_panel) until the sum of the estimates is below tol_abs + tol_rel·|value|, or
// kMaxPanels panels.
constexpr std::size_t kMaxPanels = 4096;
// No starting panel wider than this, so that the Kronrod–Gauss difference of the first
// pass is a useful estimate (as lit's kMaxPanel).
constexpr double kMaxStartPanel = M_PI / 16;

struct Panel {
  double a, b;
  PanelEstimate estimate;
  bool operator<(const Panel& other) const { return estimate.error < other.estimate.error; }
};

template <class F>
Panel kronrod_on(const F& f, double a, double b) {
  const KronrodRule& rule = gauss_kronrod_15();
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  double values[15];
  for (int i = 0; i < 15; ++i) values[i] = f(mid + half * rule.node[i]);
  return {a, b, kronrod_panel(values, half)};
}

template <class F>
PennerValue adaptive_kronrod(const F& f, const std::vector<double>& edges, double tol_abs,
                             double tol_rel) {
  std::priority_queue<Panel> panels;
  double value = 0, error = 0;
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    const Panel p = kronrod_on(f, edges[i], edges[i + 1]);
    value += p.estimate.value;
    error += p.estimate.error;
    panels.push(p);
  }
  while (error > tol_abs + tol_rel * std::fabs(value) && panels.size() < kMaxPanels) {
    const Panel worst = panels.top();
    panels.pop();
    const double mid = 0.5 * (worst.a + worst.b);
    const Panel left = kronrod_on(f, worst.a, mid), right = kronrod_on(f, mid, worst.b);
    value += left.estimate.value + right.estimate.value - worst.estimate.value;
    error += left.estimate.error + right.estimate.error - worst.estimate.error;
    panels.push(left);
    panels.push(right);
  }
  // The running sums gather rounding from the subtractions: the final sums afresh.
  PennerValue out;
  for (; !panels.empty(); panels.pop()) {
    out.value += panels.top().estimate.value;
    out.error += panels.top().estimate.error;
  }
  return out;
}

// Starting panels on [0, π]: the breaks, and edges doubling from 0.25·width/r, where the
// profile's peak at x = 0 lies, so that the peak gets panels of its own size.
std::vector<double> start_edges(double radius_mm, double width_mm,
                                std::vector<double> breaks) {
  breaks.push_back(0);
  breaks.push_back(M_PI);
  for (double x = 0.25 * width_mm / radius_mm; x < M_PI; x *= 2) breaks.push_back(x);
  std::sort(breaks.begin(), breaks.end());
  std::vector<double> edges = {0};
  for (double b : breaks) {
    if (!(b > edges.back() + 1e-14) || b > M_PI) continue;
    const double pieces = std::ceil((b - edges.back()) / kMaxStartPanel);
    const double from = edges.back();
    for (double k = 1; k < pieces; ++k) edges.push_back(from + (b - from) * k / pieces);
    edges.push_back(b);
  }
  if (edges.back() < M_PI) edges.push_back(M_PI);
  return edges;
}

// The ring's two halves folded onto x in [0, π] (R depends on |x| only):
//   ∫_{−π}^{π} q(cos(θ + x)) R dx = ∫₀^π [q(cos(θ + x)) + q(cos(θ − x))] R(2r sin(x/2)) dx.
// q(cos(θ ± x)) has its kinks (where the clamp starts) at x = |π/2 − θ| and at π minus
// that: breaks there, so that every panel is smooth.
template <class Profile>
PennerValue ring_numerator(const Profile& profile, double eta, double radius_mm, double cos_t,
                           double sin_t, double kink, double width_mm, double tol_abs) {
  auto f = [&](double x) {
    const double c = std::cos(x), s = std::sin(x);
    const double light = entering_power_density(eta, cos_t * c - sin_t * s) +
                         entering_power_density(eta, cos_t * c + sin_t * s);
    return light == 0 ? 0.0 : light * profile(2 * radius_mm * std::sin(0.5 * x));
  };
  return adaptive_kronrod(f, start_edges(radius_mm, width_mm, {kink, M_PI - kink}), tol_abs, 0);
}

// ∫_{−π}^{π} R(2r sin(|x|/2)) dx = 2 ∫₀^π, relative accuracy tol_rel.
template <class Profile>
PennerValue ring_weight(const Profile& profile, double radius_mm, double width_mm,
                        double tol_rel) {
  auto f = [&](double x) { return 2 * profile(2 * radius_mm * std::sin(0.5 * x)); };
  return adaptive_kronrod(f, start_edges(radius_mm, width_mm, {}), 0, tol_rel);
}

// D = N/W with N's target tol_d·W; the error of the ratio from both estimates.
template <class Profile>
PennerValue ring_mean(const Profile& profile, double eta, double radius_mm, double cos_t,
                      double sin_t, double kink, double width_mm, const PennerValue& weight,
                      double tol_d) {
  const PennerValue n = ring_numerator(profile, eta, radius_mm, cos_t, sin_t, kink, width_mm,
                                       tol_d * weight.value);
  PennerValue out;
  out.value = n.value / weight.value;
  out.error = (n.error + out.value * weight.error) / weight.value;
  return out;
}

void require_ring(double radius_mm, double width_mm, double tolerance) {
  if (!(radius_mm > 0) || std::isinf(radius_mm))
    throw ParameterError("radius", radius_mm, "(0, inf) mm (a finite ring)", "mm");
  if (!(width_mm > 0) || std::isinf(width_mm))
    throw ParameterError("width", width_mm, "(0, inf) mm", "mm");
  require_in_range("tolerance", tolerance, 1e-14, 1e-2, "");
}

}  // namespace

PennerValue penner_ring(const std::function<double(double rho_mm)>& profile, double eta,
                        double radius_mm, double theta_rad, double width_mm, double tolerance) {
  require_in_range("eta", eta, Domain::kEtaMin, Domain::kEtaMax, "");
  require_in_range("theta", theta_rad, 0.0, M_PI, "rad");
  require_ring(radius_mm, width_mm, tolerance);
  const PennerValue weight = ring_weight(profile, radius_mm, width_mm, tolerance);
  return ring_mean(profile, eta, radius_mm, std::cos(theta_rad), std::sin(theta_rad),
                   std::fabs(0.5 * M_PI - theta_rad), width_mm, weight,
                   tolerance * fresnel_transmittance_in(eta, 1.0));
}

PennerValue penner_ring_weight(const std::function<double(double rho_mm)>& profile,
                               double radius_mm, double width_mm, double tolerance) {
  require_ring(radius_mm, width_mm, tolerance);
  return ring_weight(profile, radius_mm, width_mm, tolerance);
}

PennerProfile penner_profile(const Medium& medium, double radius_mm,
                             const std::vector<double>& angles_deg, double tolerance) {
  const MediumQuantities q = derive(medium);
  validate_radius(medium, radius_mm);
  require_in_range("tolerance", tolerance, 1e-12, 1e-3, "");
  for (double a : angles_deg) require_in_range("angle", a, 0.0, 180.0, "deg");
  const double eta = medium.eta;
  // Jensen's total diffuse reflectance of the half-space, α'·½(e^{−k z0} + e^{−k zv}):
  // the factor that makes D, a mean of q, the exitance per unit irradiance.
  const double zv = q.z0_mm + 2 * q.zb_mm;
  const double total =
      q.albedo * (0.5 * (std::exp(-q.sigma_tr_per_mm * q.z0_mm) +
                         std::exp(-q.sigma_tr_per_mm * zv)));
  const std::size_t n = angles_deg.size();
  PennerProfile out;
  out.value.resize(n);
  out.error.assign(n, 0.0);
  if (std::isinf(radius_mm)) {  // the flat limit: lit's `local`, computed as it does
    for (std::size_t i = 0; i < n; ++i)
      out.value[i] = entering_power_density(eta, std::sin((90 - angles_deg[i]) * kDegree)) * total;
    return out;
  }
  auto dipole = [&](double rho) { return planar_dipole(q, rho); };
  // The weight's relative error is the same target: it enters D through the ratio.
  const double tol_d = tolerance * 1e-3 * fresnel_transmittance_in(eta, 1.0);
  const PennerValue weight = ring_weight(dipole, radius_mm, q.z0_mm, 1e-3 * tolerance);
  for (std::size_t i = 0; i < n; ++i) {
    const double g = angles_deg[i];
    // cos θ as sin(90° − θ), exactly 0 at the terminator; the clamp's kink at |90° − θ|.
    const PennerValue d =
        ring_mean(dipole, eta, radius_mm, std::sin((90 - g) * kDegree), std::sin(g * kDegree),
                  std::fabs(90 - g) * kDegree, q.z0_mm, weight, tol_d);
    out.value[i] = d.value * total;
    out.error[i] = d.error * total;
  }
  return out;
}

}  // namespace sss
