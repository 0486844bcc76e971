#include "sphere/single_scattering.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "numerics/quadrature.h"
#include "parameter_error.h"

namespace sss {

double henyey_greenstein(double g, double mu) {
  const double denom = 1 + g * g - 2 * g * mu;
  return (1 - g * g) / (4 * M_PI * denom * std::sqrt(denom));
}

namespace {

// A ray inside the medium from its entry, x(t) = x_i + t w for t in (0, t_end), and the
// exit y with outward normal n, described by the scalars its integrand needs, each
// computed without cancellation by the caller: with a = y − x_i, the closest approach
// t* = a·w at distance ρ = |a − t* w|, and n·a = A, n·w = B, so that for v = y − x(t)
//   d² = ρ² + (t − t*)²,  n·v = A − t B,  w·v = t* − t.
// The pencil on the sphere (x_i the pole, w = −ẑ, y at polar angle θ): ρ = R0 sin θ,
// t* = A = R0(1 − cos θ) = 2R0 sin²(θ/2), B = −cos θ, t_end = 2R0. The half-space: ρ = s,
// t* = A = 0, B = −1, t_end = ∞.
struct RayToExit {
  double rho, t_star, a_n, w_n, t_end;
};

// Depths where μo = n·v/d crosses the critical cosine μc:
// (A − tB)² = μc² (ρ² + (t − t*)²), a quadratic in t.
void critical_depths(const RayToExit& g, double mu_c, std::vector<double>& edges) {
  const double m2 = mu_c * mu_c;
  const double qa = g.w_n * g.w_n - m2, qb = 2 * (m2 * g.t_star - g.a_n * g.w_n),
               qc = g.a_n * g.a_n - m2 * (g.rho * g.rho + g.t_star * g.t_star);
  auto keep = [&](double t) {
    if (t > 0 && t < g.t_end) edges.push_back(t);
  };
  if (std::fabs(qa) < 1e-300) {
    if (qb != 0) keep(-qc / qb);
    return;
  }
  const double disc = qb * qb - 4 * qa * qc;
  if (disc < 0) return;
  const double root = std::sqrt(disc);
  // The stable pair of roots: q = −(b + sign(b)√disc)/2, t = q/a and c/q.
  const double q = -0.5 * (qb + std::copysign(root, qb));
  if (q != 0) keep(qc / q);
  keep(q / qa);
}

// ∫₀^{t_end} σs e^{−σt t} p(μs) e^{−σt d} T(μo) μo/d² dt along the ray, to rel_tol.
SingleScatteringValue along_ray(const Medium& medium, const RayToExit& geo, double rel_tol) {
  const double sigma_s = scattering_per_mm(medium), sigma_t = extinction_per_mm(medium);
  const double g_phase = medium.g, eta = medium.eta;
  const bool unbounded = std::isinf(geo.t_end);
  auto integrand = [&](double t) {
    const double along = t - geo.t_star;
    const double d2 = geo.rho * geo.rho + along * along, d = std::sqrt(d2);
    const double mu_o = (geo.a_n - t * geo.w_n) / d;
    const double transmit = exit_transmittance(eta, mu_o);
    if (transmit == 0) return 0.0;
    return sigma_s * std::exp(-sigma_t * (t + d)) * henyey_greenstein(g_phase, -along / d) *
           transmit * mu_o / d2;
  };
  // Panels: the critical depths (a √ kink where transmission starts), the closest
  // approach t* graded by ρ·2^k both ways, and the attenuation's scale 1/σt·2^k.
  std::vector<double> edges = {0.0, geo.t_star};
  if (eta > 1) critical_depths(geo, std::sqrt(1 - 1 / (eta * eta)), edges);
  for (double k = 0.125; k <= 64; k *= 2) {
    edges.push_back(geo.t_star + k * geo.rho);
    edges.push_back(geo.t_star - k * geo.rho);
    edges.push_back(k / sigma_t);
  }
  // An unbounded ray ends 60/σt past every edge: beyond, the integrand is below e^{−60}
  // of its value at the last edge.
  const double t_end = unbounded ? *std::max_element(edges.begin(), edges.end()) + 60 / sigma_t
                                 : geo.t_end;
  edges.push_back(t_end);
  edges.erase(std::remove_if(edges.begin(), edges.end(),
                             [&](double t) { return !(t >= 0 && t <= t_end); }),
              edges.end());
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  const AdaptiveValue v = adaptive_kronrod(integrand, edges, rel_tol, 0.0, 20000);
  SingleScatteringValue out;
  out.value = v.value;
  out.error = v.error + (unbounded ? std::exp(-60.0) * std::fabs(v.value) : 0.0);
  return out;
}

}  // namespace

SingleScatteringValue pencil_single_scattering(const Medium& medium, double radius_mm,
                                               double s_mm, double rel_tol) {
  validate(medium);
  const bool half_space = std::isinf(radius_mm);
  const double s_max = half_space ? Domain::kHalfSpaceDistanceMax : M_PI * radius_mm;
  if (!(s_mm > 0 && s_mm < s_max))
    throw ParameterError("distance", s_mm,
                         "(0, " + format_number(s_max) +
                             ") mm for single scattering, which diverges where the beam "
                             "enters and leaves",
                         "mm");
  if (half_space) return along_ray(medium, {s_mm, 0.0, 0.0, -1.0, INFINITY}, rel_tol);
  const double theta = s_mm / radius_mm, half_sin = std::sin(0.5 * theta);
  const double h = 2 * radius_mm * half_sin * half_sin;
  return along_ray(medium, {radius_mm * std::sin(theta), h, h, -std::cos(theta), 2 * radius_mm},
                   rel_tol);
}

}  // namespace sss
