#include "optics/fresnel.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <utility>

#include "numerics/quadrature.h"

namespace sss {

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

double normal_transmittance(double eta) { return 4 * eta / ((1 + eta) * (1 + eta)); }

double exit_transmittance(double eta, double mu_inside) {
  if (!(mu_inside > 0)) return 0.0;
  const double sin2_out = eta * eta * (1 - mu_inside * mu_inside);
  if (sin2_out >= 1) return 0.0;
  // Fresnel's transmittance is the same both ways through the interface: evaluate it for
  // the light that would arrive from outside at the exit's refracted angle.
  return fresnel_transmittance_in(eta, std::sqrt(1 - sin2_out));
}

double internal_fresnel_moment(double eta, int i) {
  static std::mutex mutex;
  static std::map<std::pair<double, int>, double> kept;
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = kept.find({eta, i});
    if (it != kept.end()) return it->second;
  }
  // Below the critical cosine R = 1 exactly: ∫₀^μc μ^i dμ = μc^{i+1}/(i + 1).
  const double mu_c = eta > 1 ? std::sqrt(1 - 1 / (eta * eta)) : 0.0;
  const double below = std::pow(mu_c, i + 1) / (i + 1);
  auto reflected = [&](double mu) { return (1 - exit_transmittance(eta, mu)) * std::pow(mu, i); };
  // R has a square-root onset at μc: panels graded towards it.
  std::vector<double> edges = {mu_c};
  for (double w = 1e-8; w < 1; w *= 4) edges.push_back(mu_c + w * (1 - mu_c));
  edges.push_back(1.0);
  const double value = below + adaptive_kronrod(reflected, edges, 1e-15, 1e-17).value;
  std::lock_guard<std::mutex> lock(mutex);
  kept[{eta, i}] = value;
  return value;
}

}  // namespace sss
