#include "sphere/first_order_curvature.h"

#include <cmath>

#include "numerics/quadrature.h"
#include "parameter_error.h"

namespace sss {
namespace {

// F(r) = (1 + kr) e^{−kr}/r³ and its derivative.
double f(double k, double r) { return (1 + k * r) * std::exp(-k * r) / (r * r * r); }
double df(double k, double r) {
  return -std::exp(-k * r) * (k * k / (r * r) + 3 * (1 + k * r) / (r * r * r * r));
}

struct Dipole {
  double k, z0, zb, scale;  // scale = 1/(4π D)
  // Φ0 = scale [e^{−k r1}/r1 − e^{−k r2}/r2], sources at z = −z0 and (image) z = 2zb + z0.
  double dz(double rho, double z) const {
    double v = 0;
    for (int i = 0; i < 2; ++i) {
      const double c = i == 0 ? -z0 : 2 * zb + z0, sign = i == 0 ? 1 : -1;
      const double r = std::hypot(rho, z - c);
      v += sign * -f(k, r) * (z - c);
    }
    return scale * v;
  }
  double drho(double rho, double z) const {
    double v = 0;
    for (int i = 0; i < 2; ++i) {
      const double c = i == 0 ? -z0 : 2 * zb + z0, sign = i == 0 ? 1 : -1;
      v += sign * -f(k, std::hypot(rho, z - c)) * rho;
    }
    return scale * v;
  }
  double dzz(double rho, double z) const {
    double v = 0;
    for (int i = 0; i < 2; ++i) {
      const double c = i == 0 ? -z0 : 2 * zb + z0, sign = i == 0 ? 1 : -1;
      const double r = std::hypot(rho, z - c);
      v += sign * (-f(k, r) - (z - c) * (z - c) * df(k, r) / r);
    }
    return scale * v;
  }
};

}  // namespace

FirstOrderCurvature first_order_curvature(const Medium& medium, const std::vector<double>& s) {
  const MediumQuantities q = derive(medium);
  for (double d : s) require_in_range("distance", d, 1e-9, 1e4, "mm");
  const Dipole p{q.sigma_tr_per_mm, q.z0_mm, q.zb_mm, 1 / (4 * M_PI * q.diffusion_mm)};
  const double k = q.sigma_tr_per_mm, d = q.zb_mm, D = q.diffusion_mm;
  // K(R) = −∂P/∂d at d = zb: ∂_z at the surface of the Poisson integral from the plane zb.
  auto kernel = [&](double r2) {
    const double r = std::sqrt(r2 + d * d);
    return -(f(k, r) + d * d / r * df(k, r)) / (2 * M_PI);
  };
  // The boundary data's radial part h(ρ) = (ρ²/2) ∂_z Φ0(ρ, zb), decaying like e^{−kρ}.
  const double rho_max = 40 / std::max(k, 1e-3) + 50 * d;
  const double width = 0.25 * std::min(d, q.z0_mm);
  const QuadratureRule& g = gauss_legendre(8);
  std::vector<double> rho, weight, h;
  for (double a = 0; a < rho_max; a += width)
    for (std::size_t i = 0; i < g.node.size(); ++i) {
      const double x = a + 0.5 * width * (g.node[i] + 1);
      rho.push_back(x);
      weight.push_back(0.5 * width * g.weight[i] * x);  // ρ dρ
      h.push_back(0.5 * x * x * p.dz(x, d));
    }
  FirstOrderCurvature out;
  out.distance_mm = s;
  for (double s0 : s) {
    // The azimuthal integral of K(|x0 − x'|) (× cos 2φ' for m = 2) by the trapezoidal rule,
    // exponentially convergent for a periodic integrand once the kernel's angular width
    // zb/s0 is resolved.
    const int n = std::max(256, int(64 * 2 * M_PI * s0 / d));
    double u0 = 0, u2 = 0;
    for (std::size_t i = 0; i < rho.size(); ++i) {
      double a0 = 0, a2 = 0;
      for (int j = 0; j < n; ++j) {
        const double phi = 2 * M_PI * (j + 0.5) / n;
        const double kv = kernel(s0 * s0 + rho[i] * rho[i] - 2 * s0 * rho[i] * std::cos(phi));
        a0 += kv;
        a2 += kv * std::cos(2 * phi);
      }
      u0 += weight[i] * h[i] * a0 * 2 * M_PI / n;
      u2 += weight[i] * h[i] * a2 * 2 * M_PI / n;
    }
    const double local = D * (0.5 * s0 * s0 * p.dzz(s0, 0) - s0 * p.drho(s0, 0));
    out.plane.push_back(-D * p.dz(s0, 0));
    out.mean.push_back(local - D * u0);
    out.deviator.push_back(local - D * u2);
  }
  return out;
}

}  // namespace sss
