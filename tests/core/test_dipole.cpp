#include <catch2/catch.hpp>
#include <cmath>

#include "dipole.h"
#include "tolerances.h"

using namespace sss;

TEST_CASE("the three dipoles agree at the entry point and split with curvature",
          "[core][dipole]") {
  const MediumQuantities q = derive({1.0, 0.01, 1.3});
  const double radius = 10.0;
  const SurfacePoint entry = surface_point(0.0, radius);
  CHECK(sphere_dipole(q, radius, entry) == Approx(planar_dipole(q, 0.0)).epsilon(1e-15));
  CHECK(chord_dipole(q, radius, entry) == Approx(planar_dipole(q, 0.0)).epsilon(1e-15));
  // Off the pole the chord is shorter than the arc, so the chord dipole is larger.
  const SurfacePoint p = surface_point(5.0, radius);
  CHECK(chord_dipole(q, radius, p) > planar_dipole(q, 5.0));
  CHECK(sphere_dipole(q, radius, p) != Approx(planar_dipole(q, 5.0)).epsilon(1e-3));
}

TEST_CASE("planar dipole matches eq. (5) written out independently", "[core][dipole]") {
  const double sigma_s = 2.0, sigma_a = 0.1, eta = 1.5, rho = 0.7;
  const MediumQuantities q = derive({sigma_s, sigma_a, eta});
  const double st = sigma_s + sigma_a, D = 1 / (3 * st), k = std::sqrt(sigma_a / D);
  const double fdr = -1.44 / (eta * eta) + 0.71 / eta + 0.668 + 0.0636 * eta;
  const double zr = 1 / st, zv = zr + 4 * D * (1 + fdr) / (1 - fdr);
  const double r = std::hypot(rho, zr), v = std::hypot(rho, zv);
  const double expected = (zr * (k + 1 / r) * std::exp(-k * r) / (r * r) +
                           zv * (k + 1 / v) * std::exp(-k * v) / (v * v)) /
                          (4 * M_PI);
  CHECK(planar_dipole(q, rho) == Approx(expected).epsilon(test::kClosedFormRelative));
}

TEST_CASE("the sphere dipole tends to the planar one as the radius grows", "[core][dipole]") {
  const MediumQuantities q = derive({1.0, 0.01, 1.3});
  const double s = 3.0;
  // (At R0 = 10 mm the gap has the other sign: the source depth and the image height
  // pull opposite ways; from 100 mm on the z0/R0 term dominates.)
  double previous_gap = NAN;
  for (double radius : {100.0, 1000.0, 10000.0}) {
    const double gap = std::abs(sphere_dipole(q, radius, surface_point(s, radius)) /
                                    planar_dipole(q, s) - 1);
    INFO("R0 = " << radius << ": gap " << gap << " after " << previous_gap);
    if (!std::isnan(previous_gap)) CHECK(previous_gap / gap == Approx(10).margin(1.5));
    previous_gap = gap;
  }
  CHECK(previous_gap < 1e-4);
}

TEST_CASE("surface points keep their digits near both poles", "[core][geometry]") {
  const double radius = 1e4;
  const SurfacePoint near = surface_point(0.5, radius);  // θ = 5e-5
  CHECK(near.sin2_half == Approx(std::pow(std::sin(0.25e-4), 2)).epsilon(1e-15));
  const SurfacePoint far = surface_point(M_PI * radius - 0.5, radius);
  // cos²(θ/2) = sin²((π − θ)/2) with π − θ = 5e-5; cos(θ) would keep only 8 digits here.
  CHECK(far.cos2_half == Approx(std::pow(std::sin(0.25e-4), 2)).epsilon(1e-9));
  CHECK(surface_point(M_PI * radius, radius).cos2_half < 1e-30);
}
