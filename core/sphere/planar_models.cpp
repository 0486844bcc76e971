#include "sphere/planar_models.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <vector>

#include "dipole.h"
#include "numerics/quadrature.h"

namespace sss {
namespace {

constexpr double kInv4Pi = 0.07957747154594766788;
constexpr double kCutoff = 50;  // e^{−50}: the weights' end, relative

// Flux factor of a source at depth z seen at surface distance ρ (without 1/4π).
double mirrored_flux(double k, double rho, double z) {
  const double r_sq = rho * rho + z * z, r = std::sqrt(r_sq);
  return z * (k + 1 / r) * std::exp(-k * r) / r_sq;
}

// Fluence factor 4πD Φ of a source at depth z and its image at −(z + 2zb), at ρ; `scale`
// (if given) gets the two terms' sum, the size of the difference's rounding (they cancel
// far from the source).
double mirrored_fluence(double k, double rho, double z, double zb, double* scale = nullptr) {
  const double r1 = std::sqrt(rho * rho + z * z), z2 = z + 2 * zb;
  const double r2 = std::sqrt(rho * rho + z2 * z2);
  const double real = std::exp(-k * r1) / r1, image = std::exp(-k * r2) / r2;
  if (scale) *scale = real + image;
  return real - image;
}

// Edges on [0, end]: geometric from `first` up to `width`, then uniform of `width`.
std::vector<double> edges_to(double end, double first, double width) {
  std::vector<double> e{0.0};
  for (double x = first; x < std::min(width, end); x *= 2) e.push_back(x);
  for (double x = width; x < end; x += width) e.push_back(x);
  e.push_back(end);
  return e;
}

// (1 − e^{−x})/x, 1 at x = 0.
double one_minus_exp_over(double x) { return x == 0 ? 1.0 : -std::expm1(-x) / x; }

}  // namespace

double planar_image_pair_fluence(const MediumQuantities& q) {
  const double k = q.sigma_tr_per_mm, zb = q.zb_mm;
  return (k > 0 ? -std::expm1(-2 * k * zb) / (2 * k) : zb) / q.diffusion_mm;
}

FreeTermValue planar_model(const MediumQuantities& q, const SphereModel& model, double rho,
                           double rel_tol) {
  const double k = q.sigma_tr_per_mm, z0 = q.z0_mm, zb = q.zb_mm, st = q.sigma_t_per_mm;
  const double first = std::max(rho, 1e-6 * z0) / 16;
  AdaptiveValue v;
  double scale = kInv4Pi;
  if (model.source == SourceModel::point) {
    if (model.boundary == BoundaryModel::extrapolated) {
      double value = planar_dipole(q, rho), size = value;
      // The flux-and-fluence exitance: c_e J + c_phi Φ, Φ the dipole's fluence.
      if (q.c_phi != 0) {
        double terms = 0;
        const double phi = kInv4Pi / q.diffusion_mm * mirrored_fluence(k, rho, z0, zb, &terms);
        size = q.c_e * value + q.c_phi * kInv4Pi / q.diffusion_mm * terms;
        value = q.c_e * value + q.c_phi * phi;
      }
      return {value, 16 * DBL_EPSILON * size};
    }
    scale = 2 * kInv4Pi;
    v = adaptive_kronrod(
        [&](double w) { return std::exp(-w) * mirrored_flux(k, rho, z0 + zb * w); },
        edges_to(kCutoff, first / zb, std::max(1.0, z0 / zb)), rel_tol);
  } else if (model.boundary == BoundaryModel::extrapolated) {
    const double ce = q.c_e, cphi_d = q.c_phi / q.diffusion_mm;
    v = adaptive_kronrod(
        [&](double t) {
          const double flux = mirrored_flux(k, rho, t) + mirrored_flux(k, rho, t + 2 * zb);
          if (cphi_d == 0) return st * std::exp(-st * t) * flux;
          return st * std::exp(-st * t) * (ce * flux + cphi_d * mirrored_fluence(k, rho, t, zb));
        },
        edges_to(kCutoff / st, first, 2 / st), rel_tol);
  } else {
    scale = 2 * kInv4Pi;
    const double a = st - 1 / zb, decay = std::min(st, 1 / zb);
    v = adaptive_kronrod(
        [&](double z) {
          const double kernel = st / zb * z * std::exp(-z / zb) * one_minus_exp_over(a * z);
          return kernel * mirrored_flux(k, rho, z);
        },
        edges_to(kCutoff / decay, first, 2 / decay), rel_tol);
  }
  return {scale * v.value, scale * v.error + 16 * DBL_EPSILON * scale * std::fabs(v.value)};
}

}  // namespace sss
