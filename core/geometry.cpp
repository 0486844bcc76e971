#include "geometry.h"

#include <cmath>

namespace sss {

SurfacePoint surface_point(double distance_mm, double radius_mm) {
  // π split in two doubles so that π − θ keeps its digits near the antipode.
  constexpr double kPiHi = 3.141592653589793116;
  constexpr double kPiLo = 1.2246467991473532e-16;
  SurfacePoint p;
  p.theta = distance_mm / radius_mm;
  const double half = 0.5 * p.theta;
  if (p.theta <= 0.5 * kPiHi) {
    const double s = std::sin(half);
    p.sin2_half = s * s;
    p.cos2_half = 1.0 - p.sin2_half;
  } else {
    const double c = std::sin(0.5 * ((kPiHi - p.theta) + kPiLo));  // cos(θ/2)
    p.cos2_half = c * c;
    p.sin2_half = 1.0 - p.cos2_half;
  }
  return p;
}

double chord_mm(const SurfacePoint& p, double radius_mm) {
  return 2.0 * radius_mm * std::sqrt(p.sin2_half);
}

}  // namespace sss
