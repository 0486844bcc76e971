// Environments (issue #22): the real spherical harmonics against RH01's printed basis,
// their orthonormality and rotation, the built-in specs, an image's split into suns and a
// smooth part, and the Funk–Hecke response against RH01's irradiance formula.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "lighting/environment.h"
#include "lighting/environment_response.h"
#include "lighting/spherical_harmonics.h"
#include "numerics/quadrature.h"

using namespace sss;

namespace {

struct Direction {
  double x, y, z;
};
Direction from_angles(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

// RH01's basis as printed (their eq. 3, six digits).
std::vector<double> rh01_basis(const Direction& d) {
  const double x = d.x, y = d.y, z = d.z;
  return {0.282095,          0.488603 * y,     0.488603 * z,
          0.488603 * x,      1.092548 * x * y, 1.092548 * y * z,
          0.315392 * (3 * z * z - 1), 1.092548 * x * z, 0.546274 * (x * x - y * y)};
}

// The clamped cosine, Lambert's zonal response, as a column.
ZonalColumns lambert(const std::vector<double>& angles) {
  ZonalColumns z;
  z.names = {"lambert"};
  z.values.resize(1);
  for (double g : angles) z.values[0].push_back(std::max(0.0, std::cos(g * M_PI / 180)));
  z.errors = {std::vector<double>(angles.size(), 0.0)};
  return z;
}

}  // namespace

TEST_CASE("Real spherical harmonics are RH01's basis to its printed digits", "[environment]") {
  std::vector<double> y;
  for (double theta : {0.0, 0.3, 1.2, M_PI / 2, 2.5, M_PI})
    for (double phi : {0.0, 0.7, -2.0, 3.0}) {
      const Direction d = from_angles(theta, phi);
      real_sh(2, d.x, d.y, d.z, y);
      const std::vector<double> expected = rh01_basis(d);
      REQUIRE(y.size() == 9);
      for (std::size_t k = 0; k < 9; ++k) {
        INFO("theta " << theta << " phi " << phi << " index " << k);
        CHECK(std::fabs(y[k] - expected[k]) <= 1e-6);  // RH01 prints 6 digits
      }
    }
}

TEST_CASE("Real spherical harmonics are orthonormal to order 40", "[environment]") {
  // Gauss–Legendre in cos θ (64 nodes: exact to degree 127) times the trapezoidal rule in
  // φ (90 nodes: exact for |m| + |m'| < 90): the products of two Y_lm, l ≤ 40, exactly.
  const int lmax = 40;
  const QuadratureRule& g = gauss_legendre(64);
  const std::size_t np = 90, n = sh_count(lmax);
  std::vector<double> gram(n * n, 0.0), y;
  for (std::size_t i = 0; i < g.node.size(); ++i)
    for (std::size_t j = 0; j < np; ++j) {
      const double z = g.node[i], s = std::sqrt(1 - z * z), phi = 2 * M_PI * j / np;
      real_sh(lmax, s * std::cos(phi), s * std::sin(phi), z, y);
      const double w = g.weight[i] * 2 * M_PI / np;
      for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = a; b < n; ++b) gram[a * n + b] += w * y[a] * y[b];
    }
  double worst = 0;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a; b < n; ++b)
      worst = std::max(worst, std::fabs(gram[a * n + b] - (a == b ? 1.0 : 0.0)));
  CHECK(worst < 1e-12);  // rounding of ~6000 terms each
}

TEST_CASE("Rotating coefficients about +z turns the function", "[environment]") {
  const int lmax = 6;
  std::vector<double> c(sh_count(lmax));
  for (std::size_t k = 0; k < c.size(); ++k) c[k] = std::sin(1.7 * k + 0.3);
  std::vector<double> rotated = c, y;
  const double alpha = 0.9;
  rotate_sh_about_z(lmax, alpha, rotated.data());
  for (double theta : {0.4, 1.3, 2.8})
    for (double phi : {0.0, 1.0, -2.5}) {
      auto value = [&](const std::vector<double>& coef, double p) {
        const Direction d = from_angles(theta, p);
        real_sh(lmax, d.x, d.y, d.z, y);
        double v = 0;
        for (std::size_t k = 0; k < coef.size(); ++k) v += coef[k] * y[k];
        return v;
      };
      CHECK(value(rotated, phi) == Approx(value(c, phi - alpha)).margin(1e-13));
    }
}

TEST_CASE("Built-in environments and their errors", "[environment]") {
  const Environment u = parse_environment_spec("uniform");
  REQUIRE(u.radiance_sh.size() == 1);
  CHECK(u.radiance_sh[0][1] == Approx(std::sqrt(4 * M_PI)));
  const Environment sun = parse_environment_spec("sun:30,-45");
  REQUIRE(sun.suns.size() == 1);
  CHECK(sun.suns[0].theta_deg == 30);
  CHECK(sun.suns[0].phi_deg == -45);
  CHECK(sun.suns[0].irradiance[2] == 1);
  const Environment grace = parse_environment_spec("rh01:grace");
  REQUIRE(grace.radiance_sh.size() == 9);
  CHECK(grace.radiance_sh[sh_index(2, 1)][0] == 0.56);  // RH01 Table 1, L21 red
  for (const char* name : {"rh01:eucalyptus", "rh01:stpeters"})
    CHECK(parse_environment_spec(name).lmax == 2);
  const Environment sky = parse_environment_spec("sky:40,10");
  CHECK(sky.suns.size() == 1);
  // The sky's horizontal irradiance 0.2 per unit colour: ∫ L cos θ dω = π L00/√(4π)·... by
  // Funk–Hecke with Lambert's β: Σ_l β_l L_l0 Y_l0(+z).
  const ZonalCoefficients z = zonal_coefficients(lambert, sky.lmax);
  std::vector<double> y;
  real_sh(sky.lmax, 0, 0, 1, y);
  double up = 0;
  for (int l = 0; l <= sky.lmax; ++l) up += z.beta[0][l] * sky.radiance_sh[sh_index(l, 0)][2] * y[sh_index(l, 0)];
  CHECK(up == Approx(0.2).epsilon(2e-3));  // the horizon's step beyond l = 24 (~1e-3)

  auto refused = [](const std::string& spec, const std::string& text) {
    INFO(spec);
    CHECK_THROWS_WITH(parse_environment_spec(spec), Catch::Contains(text));
  };
  refused("rh01:notre-dame", "'notre-dame' is not one of grace, eucalyptus, stpeters");
  refused("sun:200,0", "THETA = 200 deg is outside the valid range [0, 180] deg");
  refused("sun:10", "expected THETA,PHI");
  refused("sun:a,0", "THETA 'a' is not a number");
  refused("sky:95,0", "THETA = 95 deg is outside the valid range [0, 89.999] deg");
  refused("bright", "not a built-in environment");
}

TEST_CASE("An image splits into suns and a smooth part that keeps its power",
          "[environment]") {
  LatLongImage image;
  image.width = 64;
  image.height = 32;
  image.rgb.assign(3 * 64 * 32, 2.0f);
  const Environment flat = image_environment(image, "flat");
  CHECK(flat.suns.empty());
  // Σ of the pixels' exact solid angles is 4π: L00 = 2√(4π) to rounding.
  CHECK(flat.radiance_sh[0][0] == Approx(2 * std::sqrt(4 * M_PI)).epsilon(1e-12));
  // A hot pixel at (i, j) = (40, 10): a sun at its centre, its radiance times its solid
  // angle as irradiance, and the smooth part unchanged.
  const std::size_t i = 40, j = 10;
  for (int c = 0; c < 3; ++c) image.rgb[3 * (j * 64 + i) + c] = 1e5f;
  const Environment hot = image_environment(image, "hot");
  REQUIRE(hot.suns.size() == 1);
  const double solid = (2 * M_PI / 64) * (std::cos(M_PI * j / 32) - std::cos(M_PI * (j + 1) / 32));
  CHECK(hot.suns[0].irradiance[1] == Approx(1e5 * solid).epsilon(1e-6));
  CHECK(hot.suns[0].theta_deg == Approx((j + 0.5) * 180.0 / 32));
  CHECK(hot.suns[0].phi_deg == Approx(-180 + (i + 0.5) * 360.0 / 64));
  CHECK(hot.radiance_sh[0][0] ==
        Approx(flat.radiance_sh[0][0] - 2 * solid / std::sqrt(4 * M_PI)).epsilon(1e-12));
  image.rgb[5] = -1;
  CHECK_THROWS_WITH(image_environment(image, "bad.hdr"),
                    Catch::Contains("pixel (1, 0) has radiance -1; valid: finite and >= 0"));
}

TEST_CASE("Funk-Hecke with Lambert's response is RH01's irradiance formula", "[environment]") {
  // β of the clamped cosine: π, 2π/3, π/4, 0 (RH01 eq. 8), exactly on the split nodes.
  const ZonalCoefficients z = zonal_coefficients(lambert, 4);
  CHECK(z.beta[0][0] == Approx(M_PI).epsilon(1e-13));
  CHECK(z.beta[0][1] == Approx(2 * M_PI / 3).epsilon(1e-13));
  CHECK(z.beta[0][2] == Approx(M_PI / 4).epsilon(1e-13));
  CHECK(std::fabs(z.beta[0][3]) < 1e-13);
  CHECK(z.beta[0][4] == Approx(-M_PI / 24).epsilon(1e-12));
  // RH01 eq. 13 with their printed c1..c5, Grace Cathedral's red channel.
  const Environment grace = parse_environment_spec("rh01:grace");
  auto L = [&](int l, int m) { return grace.radiance_sh[sh_index(l, m)][0]; };
  const EnvironmentMap map = environment_map(grace, 0, lambert, 12, 6);
  const double c1 = 0.429043, c2 = 0.511664, c3 = 0.743125, c4 = 0.886227, c5 = 0.247708;
  for (std::size_t k = 0; k < map.theta_deg.size(); ++k) {
    const Direction d = from_angles(map.theta_deg[k] * M_PI / 180, map.phi_deg[k] * M_PI / 180);
    const double x = d.x, y = d.y, zz = d.z;
    const double e = c1 * L(2, 2) * (x * x - y * y) + c3 * L(2, 0) * zz * zz + c4 * L(0, 0) -
                     c5 * L(2, 0) +
                     2 * c1 * (L(2, -2) * x * y + L(2, 1) * x * zz + L(2, -1) * y * zz) +
                     2 * c2 * (L(1, 1) * x + L(1, -1) * y + L(1, 0) * zz);
    INFO("pixel " << k);
    CHECK(map.values[0][k] == Approx(e).margin(3e-6));  // c1..c5 to six digits
  }
}
