// A point on the sphere by geodesic distance from the entry point, with the half-angle
// quantities that keep small and near-antipodal angles accurate (PHYSICS.md §5).
#pragma once

namespace sss {

struct SurfacePoint {
  double theta;     // polar angle from the entry point, s/R0
  double sin2_half; // h = sin²(θ/2); 1 − cos θ = 2h
  double cos2_half; // 1 − h = cos²(θ/2); 1 + cos θ = 2(1 − h), accurate near θ = π
};

// Distance in [0, π R0]; for θ > π/2 the half-angle cosine is taken from π − θ.
SurfacePoint surface_point(double distance_mm, double radius_mm);

// Chord length |x_o − x_i| = 2 R0 sin(θ/2).
double chord_mm(const SurfacePoint& p, double radius_mm);

}  // namespace sss
