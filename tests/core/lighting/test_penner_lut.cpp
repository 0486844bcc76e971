// Penner's ring integral (lighting/penner.h) against properties derived independently of
// it, and the pre-integrated table (lighting/preintegrated_lut.h) against the
// computations it is made of.
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "dipole.h"
#include "lighting/distant_light.h"
#include "lighting/penner.h"
#include "lighting/preintegrated_lut.h"
#include "materials.h"
#include "parameter_error.h"
#include "tolerances.h"

using namespace sss;

namespace {

// ∫_a^b f by adaptive 61-point Gauss–Kronrod in long double (Boost): a rule and a
// strategy penner.cpp does not use. The integrands are evaluated in double, so 1e-15
// relative is what can be asked of it.
template <class F>
long double boost_integral(F f, long double a, long double b) {
  return boost::math::quadrature::gauss_kronrod<long double, 61>::integrate(f, a, b, 15, 1e-15L);
}

// Jensen's total diffuse reflectance of the half-space, α'·½(e^{−k z0} + e^{−k (z0+2zb)}).
double total_reflectance(const Medium& m) {
  const MediumQuantities q = derive(m);
  const double k = q.sigma_tr_per_mm;
  return q.albedo * 0.5 * (std::exp(-k * q.z0_mm) + std::exp(-k * (q.z0_mm + 2 * q.zb_mm)));
}

// The curvature scale the brief allows between a large sphere and the flat surface.
double curvature_scale(const Medium& m, double radius) {
  const MediumQuantities q = derive(m);
  return (q.z0_mm + 2 * q.zb_mm) / radius;
}

std::vector<Medium> skin1() {
  const Material* m = find_material("Skin1");
  return {m->channel(0), m->channel(1), m->channel(2)};
}

}  // namespace

TEST_CASE("Penner's ring of a constant profile is the mean of q over the circle",
          "[lighting][penner]") {
  // R = const: D(θ) = (1/2π) ∫_{−π}^{π} q(cos u) du whatever θ, = 1/π at η = 1 and
  // (1/π) ∫_0^{π/2} cos u Ft(η, cos u) du otherwise (by Boost in long double).
  for (double eta : {1.0, 1.3, 2.0}) {
    const double expected =
        eta == 1 ? 1 / M_PI
                 : double(boost_integral(
                              [&](long double u) {
                                return entering_power_density(eta, std::cos(double(u)));
                              },
                              0.0L, M_PIl / 2) /
                          M_PIl);
    for (double theta_deg : {0.0, 17.0, 60.0, 89.5, 90.0, 90.5, 135.0, 180.0}) {
      const PennerValue d = penner_ring([](double) { return 1.0; }, eta, 7.0,
                                        theta_deg * M_PI / 180, /*width=*/7.0, 1e-13);
      INFO("eta " << eta << ", theta " << theta_deg);
      // Target 1e-13 of Ft(η,1); the panels are smooth between the clamp's breaks, so the
      // Kronrod rule is far better than that: 1e-12 leaves room for the fold's sum.
      CHECK(std::fabs(d.value - expected) <= 1e-12);
      CHECK(d.error <= 1e-12);
    }
  }
}

TEST_CASE("Penner's ring of a narrow profile is q(cos theta)", "[lighting][penner]") {
  // A Gaussian of width w on a ring of radius r is a weight of variance σ² = w²/(2r²) in
  // x: D = q(cos θ) + ½ q''(θ) σ² + O(σ⁴), q'' = d²/dθ² [cos θ Ft(η, cos θ)]. Near
  // grazing Ft ≈ 2η cos θt (1/(η cos θt)² + 1/cos² θt) μ = 6.47 μ at η = 1.3, so q ≈ 6.47 μ²
  // and |q''| → 12.9 at the terminator (its maximum; 2 or less elsewhere): ½·14 σ² bounds
  // the difference, also across the clamp's kink.
  const double w = 1e-3, r = 1.0, eta = 1.3, sigma2 = w * w / (2 * r * r);
  auto gaussian = [&](double rho) { return std::exp(-(rho / w) * (rho / w)); };
  for (double theta_deg : {0.0, 30.0, 60.0, 80.0, 89.0, 90.0, 91.0, 120.0, 180.0}) {
    const double theta = theta_deg * M_PI / 180;
    const PennerValue d = penner_ring(gaussian, eta, r, theta, w, 1e-12);
    INFO("theta " << theta_deg);
    CHECK(std::fabs(d.value - entering_power_density(eta, std::cos(theta))) <= 7 * sigma2);
  }
  // And its weight: with a = r/w and the chord 2 sin(x/2) = x(1 − x²/24 + ...),
  // ∫ e^{−a²x²(1 − x²/12)} dx = (√π/a)(1 + 1/(16a²) + O(a^−4)); a^−4 = 1e-12 here, and the
  // tail past x = π is e^{−10^6}.
  const PennerValue weight = penner_ring_weight(gaussian, r, w, 1e-12);
  const double a = r / w;
  CHECK(weight.value == Approx(std::sqrt(M_PI) / a * (1 + 1 / (16 * a * a))).epsilon(1e-11));
}

TEST_CASE("Penner's ring: the lit and the dark side differ by cos theta <cos x>",
          "[lighting][penner]") {
  // At η = 1, q(μ) − q(−μ) = μ, and the weight w(x) = R(2r sin(|x|/2)) is even, so
  //   D(θ) − D(π − θ) = ∫ cos(θ + x) w dx / ∫ w dx = cos θ <cos x>_w
  // whatever the clamp does: both halves of the ring and the breaks must be right. <cos x>_w
  // by Boost, on the planar dipole of σs' = 1, σa = 0.01 at r = 20 mm.
  const Medium m{1.0, 0.01, 1.0};
  const MediumQuantities q = derive(m);
  const double r = 20;
  auto w = [&](long double x) { return planar_dipole(q, 2 * r * std::sin(double(x) / 2)); };
  auto cw = [&](long double x) { return std::cos(x) * w(x); };
  long double num = 0, den = 0;
  const long double edges[] = {0, 0.02L, 0.1L, 0.5L, M_PIl};  // split at the peak's scale z0/r
  for (int p = 0; p < 4; ++p) {
    num += boost_integral(cw, edges[p], edges[p + 1]);
    den += boost_integral(w, edges[p], edges[p + 1]);
  }
  const double mean_cos = double(num / den);
  auto dipole = [&](double rho) { return planar_dipole(q, rho); };
  for (double theta_deg : {0.0, 10.0, 45.0, 80.0, 89.9, 90.0}) {
    const double theta = theta_deg * M_PI / 180;
    const double lit = penner_ring(dipole, 1.0, r, theta, q.z0_mm, 1e-12).value;
    const double dark = penner_ring(dipole, 1.0, r, M_PI - theta, q.z0_mm, 1e-12).value;
    INFO("theta " << theta_deg);
    // Each ring to 1e-12 (its target), Boost's ratio to ~1e-16: 1e-11 keeps a margin.
    CHECK(std::fabs((lit - dark) - std::cos(theta) * mean_cos) <= 1e-11);
  }
}

TEST_CASE("Penner on a large sphere tends to lit's local column", "[lighting][penner]") {
  const Medium m = skin1()[0];
  std::vector<double> angles;
  for (int g = 0; g <= 180; g += 5) angles.push_back(g);
  angles.push_back(89.5);
  angles.push_back(90.5);
  const LitProfile flat = lit_profile(m, INFINITY, angles);

  SECTION("the half-space is local to the bit") {
    const PennerProfile p = penner_profile(m, INFINITY, angles);
    for (std::size_t i = 0; i < angles.size(); ++i) CHECK(p.value[i] == flat.local[i]);
  }
  SECTION("R0 = 1e4 mm: within the curvature scale (z0 + 2 zb)/R0 away from the terminator") {
    const double r = 1e4, scale = curvature_scale(m, r);
    const PennerProfile p = penner_profile(m, r, angles);
    const double peak = fresnel_transmittance_in(m.eta, 1) * total_reflectance(m);
    for (std::size_t i = 0; i < angles.size(); ++i) {
      INFO("gamma " << angles[i]);
      const double mu = std::cos(angles[i] * M_PI / 180);
      if (mu >= 0.1)  // relative, where local is not small
        CHECK(std::fabs(p.value[i] - flat.local[i]) <= scale * flat.local[i]);
      else if (mu <= -0.1)  // the dark side: what spreads round the terminator, tiny
        CHECK(p.value[i] <= scale * peak);
    }
  }
  SECTION("the approach is quadratic in 1/R0") {
    // D − q(cos θ) = ½ q''(θ) <x²>_w + O(<x⁴>), and the weight's <x²> scales as 1/r²
    // (ρ = r x): ten times the radius, a hundredth of the difference. The band [80, 120]
    // leaves room for the O(1/r⁴) term and the log-like tail of <x²> of the dipole.
    const std::vector<double> some = {0.0, 30.0, 60.0};
    const PennerProfile near = penner_profile(m, 1e3, some), far = penner_profile(m, 1e4, some);
    const LitProfile local = lit_profile(m, INFINITY, some);
    for (std::size_t i = 0; i < some.size(); ++i) {
      const double ratio = (near.value[i] - local.local[i]) / (far.value[i] - local.local[i]);
      INFO("gamma " << some[i]);
      CHECK(ratio >= 80);
      CHECK(ratio <= 120);
    }
  }
  SECTION("normalisation: N.L = 1 on a large sphere is Ft(eta, 1) Rd") {
    for (const Medium& c : skin1()) {
      const double r = 1e4;
      const double expected = 4 * c.eta / ((1 + c.eta) * (1 + c.eta)) * total_reflectance(c);
      const PennerProfile p = penner_profile(c, r, {0.0});
      // D(0) = Ft(η,1)(1 − O(<x²>)): far inside the curvature scale, which bounds it.
      CHECK(std::fabs(p.value[0] - expected) <= curvature_scale(c, r) * expected);
      CHECK(p.value[0] < expected);  // a mean of q ≤ its maximum, with weight off x = 0
    }
  }
}

TEST_CASE("The pre-integrated table's axes are cell centres, row 0 the flattest",
          "[lighting][lut]") {
  LutSpec spec;
  spec.width = 8;
  spec.height = 4;
  spec.min_radius_mm = 2;
  spec.max_radius_mm = 200;
  const PreintegratedLut lut = lut_axes(skin1(), spec);
  REQUIRE(lut.n_dot_l.size() == 8);
  REQUIRE(lut.radius_mm.size() == 4);
  for (std::size_t i = 0; i < 8; ++i) {
    CHECK(lut.n_dot_l[i] == Approx(-1 + (2.0 * i + 1) / 8).margin(1e-15));
    CHECK(lut.n_dot_l[i] == -lut.n_dot_l[7 - i]);  // symmetric about 0, exactly
    CHECK(lut.angle_deg[i] == Approx(std::acos(lut.n_dot_l[i]) * 180 / M_PI));
  }
  const double c_min = 1 / 200.0, c_max = 1 / 2.0;
  for (std::size_t j = 0; j < 4; ++j) {
    CHECK(lut.curvature_per_mm[j] == Approx(c_min + (j + 0.5) * (c_max - c_min) / 4));
    CHECK(lut.radius_mm[j] == Approx(1 / lut.curvature_per_mm[j]));
    CHECK(lut.radius_mm[j] > 2);
    CHECK(lut.radius_mm[j] < 200);
    if (j > 0) CHECK(lut.radius_mm[j] < lut.radius_mm[j - 1]);
  }
}

TEST_CASE("The table's rows are lit_profiles and penner_profile, unchanged", "[lighting][lut]") {
  const std::vector<Medium> rgb = skin1();
  LutSpec spec;
  spec.width = 9;
  spec.height = 3;
  for (LutModel model : {LutModel::exact, LutModel::dipole, LutModel::penner, LutModel::best}) {
    spec.model = model;
    const PreintegratedLut lut = preintegrated_lut(rgb, spec);
    REQUIRE(lut.value.size() == 9 * 3 * 3);
    for (std::size_t j = 0; j < spec.height; ++j) {
      // The same calls on the same doubles: the same numbers, to the bit.
      if (model == LutModel::penner) {
        for (std::size_t c = 0; c < 3; ++c) {
          const PennerProfile p = penner_profile(rgb[c], lut.radius_mm[j], lut.angle_deg);
          for (std::size_t i = 0; i < spec.width; ++i) CHECK(lut.at(j, i, c) == p.value[i]);
        }
        continue;
      }
      // lit_profiles keeps its Funk–Hecke moments in sets of a fixed size per request, so
      // the same call gives the same numbers whatever ran before it.
      // best is the exact column of the best model; a value not above its error is 0.
      LitOptions options;
      if (model == LutModel::best) options.model = preset_model(ModelPreset::best);
      const std::vector<LitProfile> p =
          lit_profiles(rgb, lut.radius_mm[j], lut.angle_deg, options);
      for (std::size_t c = 0; c < 3; ++c)
        for (std::size_t i = 0; i < spec.width; ++i) {
          if (model == LutModel::dipole)
            CHECK(lut.at(j, i, c) == p[c].dipole[i]);
          else
            CHECK(lut.at(j, i, c) == (p[c].significant(i) ? p[c].exact[i] : 0.0));
        }
    }
  }
}

TEST_CASE("The table refuses bad options, naming them", "[lighting][lut]") {
  const std::vector<Medium> rgb = skin1();
  auto refused = [&](LutSpec spec, const std::string& parameter, const std::string& text) {
    try {
      validate_lut(rgb, spec);
      FAIL("accepted: " << parameter);
    } catch (const ParameterError& e) {
      CHECK(e.parameter() == parameter);
      CHECK_THAT(e.what(), Catch::Contains(text));
    }
  };
  CHECK_NOTHROW(validate_lut(rgb, LutSpec{}));  // the defaults suit Skin1
  struct Case {
    void (*set)(LutSpec&);
    const char* parameter;
    const char* text;
  };
  const Case cases[] = {
      {[](LutSpec& s) { s.width = 1; }, "width", "[2, 4096]"},
      {[](LutSpec& s) { s.height = 5000; }, "height", "[2, 4096]"},
      // Skin1 r: z0 = 1/0.772 mm, 1.01 z0 = 1.308 mm (g and b allow less)
      {[](LutSpec& s) { s.min_radius_mm = 1.0; }, "min-radius", "channel r"},
      {[](LutSpec& s) { s.min_radius_mm = 300; }, "min-radius", "200) mm"},
      {[](LutSpec& s) { s.max_radius_mm = 2e4; }, "max-radius", "10000] mm"},
      {[](LutSpec& s) { s.tolerance = 0.1; }, "tolerance", "[1e-12, 0.001]"},
  };
  for (const Case& c : cases) {
    LutSpec s;
    c.set(s);
    refused(s, c.parameter, c.text);
  }
}
