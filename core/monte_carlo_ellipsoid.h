// Monte Carlo photon transport in an ellipsoid x²/a² + y²/b² + z²/c² = 1 (issue #23): the
// walk of mc_transport.h with its exact ray–quadric intersections, the pencil beam entering
// normally at the pole (0, 0, c), whose principal curvatures are κ1 = c/a² (along x) and
// κ2 = c/b² (along y). Exits are tallied by where they lie from the pole:
//   s, the arc length from the pole along the plane section through the z axis at the
//     exit's azimuth φ (an ellipse of semi-axes r_φ, c with 1/r_φ² = cos²φ/a² + sin²φ/b²):
//     on a sphere, the geodesic distance; near the pole of any ellipsoid, the geodesic's to
//     second order;
//   φ folded into [0°, 90°] by the ellipsoid's two mirror planes,
// in rings of s within sectors of φ around given directions (0°: along the a axis, the
// principal direction of κ1), per unit area of the ellipsoid (each patch's area by
// Gauss–Legendre over its (t, φ) parametrisation) and unit incident power.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <vector>

#include "monte_carlo.h"
#include "sphere/sphere_model.h"

namespace sss {

struct Ellipsoid {
  double a = 10, b = 10, c = 10;  // semi-axes, mm
  double kappa1() const { return c / (a * a); }  // at the pole, along x
  double kappa2() const { return c / (b * b); }  // along y
  // The normal curvature along the direction φ from x at the pole (Euler).
  double kappa(double phi_rad) const;
};

// The section arc length s and the folded azimuth φ ∈ [0, π/2] of a point on the ellipsoid.
void ellipsoid_section_coordinates(const Ellipsoid& e, double x, double y, double z, double* s,
                                   double* phi);
// The area of the ellipsoid where s ∈ [s0, s1] and the folded φ ∈ [φ0, φ1] (all four
// mirror copies), mm².
double ellipsoid_patch_area(const Ellipsoid& e, double s0, double s1, double phi0, double phi1);
// The section's arc length from the pole to the polar parameter t (point (r_φ sin t, c cos t)).
double section_arc_length(const Ellipsoid& e, double phi, double t);

// Under the distant light from +z (walk.light = directional) the exits are tallied instead
// by γ, the angle between the exit's normal and +z, in rings of walk.ring_angles_deg ±
// ring_width/2, within sectors of the normal's folded azimuth (0°: the principal section
// along x, 90°: along y), per unit area (by the Gauss map, dA = dΩ_n/K) and unit
// irradiance: B/E0 as for the sphere.
// The principal curvatures at the point whose outward normal is n (γ, φ): along the
// section through the z axis and across it, (κ_section, κ_across); for the pencil's pole
// they are (κ1, κ2) at φ = 0.
void ellipsoid_curvatures_at_normal(const Ellipsoid& e, double gamma, double phi,
                                    double* kappa_section, double* kappa_across);
// The area of the points whose normals have γ ∈ [γ0, γ1] and folded φ ∈ [φ0, φ1] (four
// mirror copies), mm².
double ellipsoid_normal_patch_area(const Ellipsoid& e, double gamma0, double gamma1, double phi0,
                                   double phi1);

struct McEllipsoidOptions {
  McOptions walk;            // σs', σa, g, η, photons, seed, batches; ring_edges_mm in s
                             // (pencil) or ring_angles_deg, ring_width_deg (directional)
  Ellipsoid shape;
  std::vector<double> sector_deg = {0, 45, 90};  // folded φ of each sector's centre
  double sector_half_width_deg = 15;
};

struct McEllipsoidResult {
  std::vector<double> ring_inner_mm, ring_outer_mm, ring_centre_mm;  // directional: γ, degrees
  std::vector<std::vector<McEstimate>> exitance;  // [sector][ring], per unit incident power
                                                  // (directional: per unit irradiance)
  McEstimate reflected;  // fraction of the incident power (directional: of the power on the
                         // projected ellipse, specular reflection at entry included in the rest)
  std::uint64_t photons = 0;
};

// The curvature rules a renderer could use, on the tally's rings (issue #23), each the
// sphere `model` (sphere/sphere_model.h) at the radius the rule gives; NaN where that sphere
// has no solution (R0 < 1.01 z0):
//   planar       the model on the half-space
//   mean         on the sphere of the mean curvature: at the pole (pencil), or at the point
//                whose normal is the ring's (light: (κ_section + κ_across)/2 there)
//   directional  on the sphere of the normal curvature along each sector's direction at the
//                pole (pencil, Euler), or along the light's gradient at the point (light:
//                κ_section)
// Pencil: ring-averaged as the sphere Monte Carlo's columns are (diffusion_rings); light:
// lit at the ring's centre angle.
//   first_order  (pencil only) the planar column times the first-order curvature correction
//                1 + (H A(s) + Δ cos 2φ B(s))/J0(s) of the paper's model
//                (sphere/first_order_curvature.h), at the ring's centre
struct EllipsoidRules {
  std::vector<double> planar;                     // [ring]
  std::vector<std::vector<double>> mean, directional, first_order;  // [sector][ring]
};
EllipsoidRules ellipsoid_rules(const McEllipsoidOptions& options, const SphereModel& model);

// The tally of photons from the walk (either backend), in photon order; the constructor
// validates as mc_ellipsoid_cpu does and makes the walk's setup.
class EllipsoidTally {
 public:
  explicit EllipsoidTally(const McEllipsoidOptions& options);
  const sss_mc_setup& setup() const { return setup_; }
  EllipsoidTally empty_copy() const {  // the same rings, nothing tallied
    EllipsoidTally t = *this;
    std::fill(t.photons_.begin(), t.photons_.end(), 0);
    std::fill(t.reflected_.begin(), t.reflected_.end(), 0.0);
    for (auto& b : t.patch_) std::fill(b.begin(), b.end(), 0.0);
    return t;
  }
  void add(const sss_mc_photon& photon, std::uint64_t index);
  void merge(const EllipsoidTally& other);
  McEllipsoidResult result() const;

 private:
  McEllipsoidOptions o_;
  bool directional_ = false;
  sss_mc_setup setup_{};
  std::vector<double> inner_, outer_;
  std::vector<std::uint64_t> photons_;
  std::vector<double> reflected_;
  std::vector<std::vector<double>> patch_;  // [batch][sector · rings + ring]
};

// Throws ParameterError (the walk's options; semi-axes in [0.1, 1e4] mm; sectors within
// [0, 90]; ring edges increasing in [0, the shortest half section]).
McEllipsoidResult mc_ellipsoid_cpu(const McEllipsoidOptions& options,
                                   const McProgress& progress = {},
                                   const std::atomic<bool>* cancel = nullptr);

}  // namespace sss
