#include "dipole.h"

#include <cmath>

namespace sss {
namespace {

constexpr double kInv4Pi = 0.07957747154594766788;

// One pole of eq. (5): depth (k + 1/r) e^{−kr}/r², given r².
double pole(double depth_mm, double k, double r_sq) {
  if (std::isinf(r_sq)) return 0.0;  // also avoids 0·∞ in e^{−kr} at k = 0
  const double r = std::sqrt(r_sq);
  return depth_mm * (k + 1.0 / r) * std::exp(-k * r) / r_sq;
}

double dipole_from_squares(const MediumQuantities& q, double r1_sq, double r2_sq) {
  const double zv = q.z0_mm + 2.0 * q.zb_mm;
  return kInv4Pi * (pole(q.z0_mm, q.sigma_tr_per_mm, r1_sq) +
                    pole(zv, q.sigma_tr_per_mm, r2_sq));
}

}  // namespace

double planar_dipole(const MediumQuantities& q, double rho_mm) {
  const double zv = q.z0_mm + 2.0 * q.zb_mm;
  const double rho_sq = rho_mm * rho_mm;
  return dipole_from_squares(q, rho_sq + q.z0_mm * q.z0_mm, rho_sq + zv * zv);
}

double sphere_dipole(const MediumQuantities& q, double radius_mm, const SurfacePoint& p) {
  // |x − (R0 − z0) n|² = z0² + 4 R0 (R0 − z0) h, |x − (R0 + zv) n|² = zv² + 4 R0 (R0 + zv) h
  const double zv = q.z0_mm + 2.0 * q.zb_mm;
  const double four_r0_h = 4.0 * radius_mm * p.sin2_half;
  return dipole_from_squares(q, q.z0_mm * q.z0_mm + four_r0_h * (radius_mm - q.z0_mm),
                             zv * zv + four_r0_h * (radius_mm + zv));
}

double chord_dipole(const MediumQuantities& q, double radius_mm, const SurfacePoint& p) {
  return planar_dipole(q, chord_mm(p, radius_mm));
}

}  // namespace sss
